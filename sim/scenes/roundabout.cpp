// Roundabout: 4 arms of 60 m, 2 lanes per direction, counter-clockwise ring. Built in the frame
// where the west arm's inbound lanes run along +x from x = 0 with the yellow centre line at
// y = -1.75 (right-hand traffic: inbound lane 0 at y = -3.5). Each quarter is the previous one
// rotated by 90 degrees about the ring centre, which the construction puts at (105.433, -1.749).
#include <array>

#include "sim/scene_catalog.h"

namespace copo::sim {
namespace {

constexpr double kArmLength = 60.0;
constexpr double kWestTail = 10.0;  // MetaDrive's first block's lead-in road

struct Pose {
  Vec2 p;
  double heading;
};

Pose rotate_about(Pose pose, Vec2 origin, double angle) {
  return {origin + (pose.p - origin).rotated(angle), pose.heading + angle};
}

// Ring centre: the point about which a 90-degree rotation maps one quarter's entry point onto
// the next one's (the ring is a chain of arcs, so this is where 4-fold symmetry puts it).
Vec2 ring_centre(Pose entry_end, Pose next_entry_end) {
  // next = O + R90 (p - O)  =>  (I - R90) O = next - R90 p, with R90 = [[0,-1],[1,0]].
  const Vec2 rp{-entry_end.p.y, entry_end.p.x};
  const Vec2 b = next_entry_end.p - rp;
  return {0.5 * (b.x - b.y), 0.5 * (b.x + b.y)};
}

}  // namespace

static std::shared_ptr<const RoadNetwork> build_roundabout(int version) {
  const double w = kLaneWidth;
  const auto W = LineType::kContinuousWhite;
  const auto Y = LineType::kContinuousYellow;
  const auto B = LineType::kBroken;
  const auto N = LineType::kNone;
  // MetaDrive's entry and exit arcs have no lines but the kerb on their right, and its ring's
  // outer lane a broken line where the exits leave it (version 2); version 1 lined them.
  const bool md = version >= 2;
  const LineType arc_left = md ? N : W, arc_between = md ? N : B, ring_b_right = md ? B : W;

  // Quarter 0 start poses of lane 0, found by driving the pen along the spec's chain.
  const Pose arm_in0{{0.0, -1.75 - 0.5 * w}, 0.0};
  RoadPen probe(arm_in0.p, arm_in0.heading, 2, w);
  probe.straight(kArmLength);
  const Pose entry0{probe.pos(), probe.heading()};
  probe.arc(13.5, 70, -1);
  const Pose ring_a0{probe.pos(), probe.heading()};
  probe.arc(37.0, 50, +1);
  const Pose split0{probe.pos(), probe.heading()};
  probe.arc(31.09, 40, +1);
  const Pose next_ring_a0{probe.pos(), probe.heading()};
  const Vec2 centre = ring_centre(ring_a0, next_ring_a0);
  // Outbound lanes of the west arm end at x = 0; they start where the previous quarter's exit
  // arc ends, i.e. the rotation of quarter 0's exit end by -90 degrees.
  RoadPen exit_probe(split0.p, split0.heading, 2, w);
  exit_probe.arc(13.5, 70, -1);
  const Pose arm_out_of_next{exit_probe.pos(), exit_probe.heading()};
  const Pose arm_out0 = rotate_about(arm_out_of_next, centre, -0.5 * kPi);

  auto net = std::make_shared<RoadNetwork>("roundabout");
  static const char* kArmNames[4] = {"west", "south", "east", "north"};
  std::array<int, 4> arm_in{}, arm_out{}, entry{}, ring_a{}, exit{}, ring_b{};
  for (int k = 0; k < 4; ++k) {
    const double a = 0.5 * kPi * k;
    const std::string arm = kArmNames[k];
    auto make = [&](const std::string& name, Pose start, auto build, LineType left, LineType right,
                    bool sidewalk, LineType between = LineType::kBroken) {
      const Pose s = rotate_about(start, centre, a);
      RoadPen pen(s.p, s.heading, 2, w);
      Road road;
      road.name = name;
      road.lanes = build(pen);
      set_lines(road.lanes, left, between, right);
      road.sidewalk_right = sidewalk;
      road.arm = k;
      return road;
    };
    Road r_in = make(
        arm + "_in", arm_in0, [](RoadPen& p) { return p.straight(kArmLength); }, Y, W, true);
    r_in.spawn = true;
    if (k == 0) r_in.spawn_from = 10.0;  // the road from the origin (RoadNetwork: spawn_from)
    arm_in[k] = net->add_road(std::move(r_in));
    // MetaDrive's west arm is its first block: a 10 m road and a 50 m one each way, and the way
    // out ends at the 50 m road (its destination, so arrival is 10 m earlier than at x = 0).
    const double out_length = md && k == 0 ? kArmLength - kWestTail : kArmLength;
    Road r_out = make(
        arm + "_out", arm_out0, [&](RoadPen& p) { return p.straight(out_length); }, Y, W, true);
    r_out.destination = true;
    arm_out[k] = net->add_road(std::move(r_out));
    entry[k] = net->add_road(make(
        arm + "_entry", entry0, [](RoadPen& p) { return p.arc(13.5, 70, -1); }, arc_left, W, true,
        arc_between));
    ring_a[k] = net->add_road(make(
        arm + "_ring_a", ring_a0, [](RoadPen& p) { return p.arc(37.0, 50, +1); }, W, W, false));
    exit[k] = net->add_road(make(
        arm + "_exit", split0, [](RoadPen& p) { return p.arc(13.5, 70, -1); }, arc_left, W, true,
        arc_between));
    ring_b[k] = net->add_road(make(
        arm + "_ring_b", split0, [](RoadPen& p) { return p.arc(31.09, 40, +1); }, W, ring_b_right,
        false));
  }
  if (md) {
    // The west way out's last 10 m (MetaDrive's road "->>" to "->"), past the destination.
    RoadPen pen(arm_out0.p + unit_vector(arm_out0.heading) * (kArmLength - kWestTail),
                arm_out0.heading, 2, w);
    Road tail;
    tail.name = "west_out_tail";
    tail.lanes = pen.straight(kWestTail);
    set_lines(tail.lanes, Y, LineType::kBroken, W);
    tail.sidewalk_right = true;
    tail.arm = 0;
    net->connect(arm_out[0], net->add_road(std::move(tail)));
  }
  for (int k = 0; k < 4; ++k) {
    // Traffic on the ring has the right of way over entering traffic.
    net->mutable_road(ring_a[k]).priority = 1;
    net->mutable_road(ring_b[k]).priority = 1;
  }
  for (int k = 0; k < 4; ++k) {
    const int n = (k + 1) % 4;
    net->connect(arm_in[k], entry[k]);
    net->connect(entry[k], ring_a[k]);
    net->connect(ring_a[k], exit[k]);
    net->connect(ring_a[k], ring_b[k]);
    net->connect(exit[k], arm_out[n]);
    net->connect(ring_b[k], ring_a[n]);
  }
  if (md) net->mark_road_edges_side();
  net->finalize();
  return net;
}

namespace {

SceneSpec roundabout_spec() {
  SceneSpec spec;
  spec.name = "roundabout";
  spec.order = 0;
  spec.default_agents = 40;
  spec.observation_size = 91;
  spec.build_network = build_roundabout;
  return spec;
}

const SceneRegistration kRegistration(roundabout_spec());

}  // namespace

}  // namespace copo::sim
