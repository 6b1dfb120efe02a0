// Intersection: 4-way, 2 lanes per direction, 4 arms of 60 m and a 30.5 m box. Same frame as the
// roundabout: the west arm's inbound lanes run along +x from x = 0, centre line at y = -1.75,
// so the box spans x in [60, 90.5] and its centre is (75.25, -1.75). Inside the box every
// movement (right, straight, left, U-turn) is its own 2-lane road without painted lines, except
// the kerb on the outside of the right turn.
#include <array>

#include "sim/scene_catalog.h"

namespace copo::sim {

// Version 2 differs from 1 only in the road edges: MetaDrive's SIDE lines, with sidewalks.
static std::shared_ptr<const RoadNetwork> build_intersection(int version) {
  const double w = kLaneWidth;
  const double arm_length = 60.0;
  const double box = 30.5;
  const Vec2 centre{arm_length + 0.5 * box, -1.75};
  const auto W = LineType::kContinuousWhite;
  const auto Y = LineType::kContinuousYellow;
  const auto B = LineType::kBroken;
  const auto N = LineType::kNone;

  struct Pose {
    Vec2 p;
    double heading;
  };
  auto rotate = [&](Pose pose, double a) {
    return Pose{centre + (pose.p - centre).rotated(a), pose.heading + a};
  };
  const Pose arm_in0{{0.0, -1.75 - 0.5 * w}, 0.0};
  const Pose box_in0{{arm_length, -1.75 - 0.5 * w}, 0.0};
  const Pose arm_out0{{arm_length, -1.75 + 0.5 * w}, kPi};

  auto net = std::make_shared<RoadNetwork>("intersection");
  static const char* kArmNames[4] = {"west", "south", "east", "north"};
  std::array<int, 4> arm_in{}, arm_out{}, right{}, straight{}, left{}, uturn{};
  for (int k = 0; k < 4; ++k) {
    const double a = 0.5 * kPi * k;
    const std::string arm = kArmNames[k];
    auto make = [&](const std::string& name, Pose start, auto build, LineType l, LineType b,
                    LineType r, bool sidewalk) {
      const Pose s = rotate(start, a);
      RoadPen pen(s.p, s.heading, 2, w);
      Road road;
      road.name = name;
      road.lanes = build(pen);
      set_lines(road.lanes, l, b, r);
      road.sidewalk_right = sidewalk;
      road.arm = k;
      return road;
    };
    Road r_in = make(
        arm + "_in", arm_in0, [&](RoadPen& p) { return p.straight(arm_length); }, Y, B, W, true);
    r_in.spawn = true;
    if (k == 0) r_in.spawn_from = 10.0;  // the road from the origin (RoadNetwork: spawn_from)
    arm_in[k] = net->add_road(std::move(r_in));
    Road r_out = make(
        arm + "_out", arm_out0, [&](RoadPen& p) { return p.straight(arm_length); }, Y, B, W, true);
    r_out.destination = true;
    arm_out[k] = net->add_road(std::move(r_out));
    right[k] = net->add_road(make(
        arm + "_right", box_in0, [](RoadPen& p) { return p.arc(13.5, 90, -1); }, N, N, W, true));
    straight[k] = net->add_road(make(
        arm + "_straight", box_in0, [&](RoadPen& p) { return p.straight(box); }, N, N, N, false));
    left[k] = net->add_road(make(
        arm + "_left", box_in0, [](RoadPen& p) { return p.arc(17.0, 90, +1); }, N, N, N, false));
    uturn[k] = net->add_road(make(
        arm + "_uturn", box_in0, [](RoadPen& p) { return p.arc(1.75, 180, +1); }, N, N, N, false));
  }
  // Straight and right-turning traffic has the right of way over left turns and U-turns.
  for (int k = 0; k < 4; ++k) {
    net->mutable_road(straight[k]).priority = 1;
    net->mutable_road(right[k]).priority = 1;
  }
  // Rotating by +90 degrees maps west to south: the arm to the right of arm k is k + 1.
  for (int k = 0; k < 4; ++k) {
    for (int movement : {right[k], straight[k], left[k], uturn[k]})
      net->connect(arm_in[k], movement);
    net->connect(right[k], arm_out[(k + 1) % 4]);
    net->connect(straight[k], arm_out[(k + 2) % 4]);
    net->connect(left[k], arm_out[(k + 3) % 4]);
    net->connect(uturn[k], arm_out[k]);
  }
  if (version >= 2) net->mark_road_edges_side();
  net->finalize();
  return net;
}

namespace {

SceneSpec intersection_spec() {
  SceneSpec spec;
  spec.name = "intersection";
  spec.order = 1;
  spec.default_agents = 30;
  spec.observation_size = 91;
  spec.build_network = build_intersection;
  return spec;
}

const SceneRegistration kRegistration(intersection_spec());

}  // namespace

}  // namespace copo::sim
