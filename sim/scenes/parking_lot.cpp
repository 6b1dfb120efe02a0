// Parking Lot: one lane per direction. An entry road 0-20, an aisle 20-42.5 with 8 parking
// spaces (8 x 3.5 m, spaces 1-4 on the -y side and 5-8 on the +y side at x = 24, 27.5, 31,
// 34.5), and a T-junction (corner radius 10, 10 m arms) centred at (54.25, -1.75). Each space is
// reached from the near aisle lane by a 90-degree arc of radius 4 and from the far lane by the
// same arc plus a 3.5 m straight across the near lane; leaving works the same way in reverse.
// The aisle lanes are cut into segments at every point where such an arc joins them.
#include "sim/scenes/parking_lot.h"

#include <algorithm>
#include <array>
#include <map>
#include <stdexcept>
#include <string>

#include "sim/scene_catalog.h"

namespace copo::sim {
namespace {

constexpr double kEast = 0.0, kWest = kPi, kNorth = 0.5 * kPi, kSouth = -0.5 * kPi;
constexpr double kYEast = -3.5, kYWest = 0.0;  // aisle lane centres either side of y = -1.75
constexpr double kArc = 4.0;
constexpr double kSpaceLength = 8.0;

// One-lane roads of the first network and the T-junction (broken lines between lanes).
int add_lot_road(RoadNetwork& net, const std::string& name, std::vector<Lane> lanes, LineType left,
                 LineType right, bool sidewalk) {
  Road r;
  r.name = name;
  r.lanes = std::move(lanes);
  set_lines(r.lanes, left, LineType::kBroken, right);
  r.sidewalk_right = sidewalk;
  return net.add_road(std::move(r));
}
std::vector<Lane> straight(Vec2 a, Vec2 b) { return {Lane::straight_between(a, b, kLaneWidth)}; }
std::vector<Lane> arc(Vec2 start, double heading, double radius, double sweep_deg, int turn) {
  RoadPen pen(start, heading, 1, kLaneWidth);
  return pen.arc(radius, sweep_deg, turn);
}

}  // namespace

void add_parking_t_junction(RoadNetwork& network, int aisle_end, int aisle_start, int west_in,
                            int west_out, bool metadrive_lines) {
  RoadNetwork* net = &network;
  const double w = kLaneWidth;
  const auto Y = LineType::kContinuousYellow;
  const auto W = LineType::kContinuousWhite;
  const auto B = LineType::kBroken;
  const auto N = LineType::kNone;
  auto add = [&](const std::string& name, std::vector<Lane> lanes, LineType left, LineType right,
                 bool sidewalk) {
    return add_lot_road(*net, name, std::move(lanes), left, right, sidewalk);
  };
  // T-junction: the aisle meets a north-south road of 10 m arms; box x in [42.5, 66].
  const double cx = 54.25, cy = -1.75, half = 11.75;
  const double x_south_lane = cx - 0.5 * w, x_north_lane = cx + 0.5 * w;  // southbound / northbound
  const int north_in = add(
      "north_in", straight({x_south_lane, cy + half + 10}, {x_south_lane, cy + half}), Y, W, true);
  const int north_out = add(
      "north_out", straight({x_north_lane, cy + half}, {x_north_lane, cy + half + 10}), Y, W, true);
  const int south_in = add(
      "south_in", straight({x_north_lane, cy - half - 10}, {x_north_lane, cy - half}), Y, W, true);
  const int south_out = add(
      "south_out", straight({x_south_lane, cy - half}, {x_south_lane, cy - half - 10}), Y, W, true);
  const double box_west = cx - half;
  const int e_right = add("t_east_right", arc({box_west, kYEast}, kEast, 10.0, 90, -1), N, W, true);
  const int e_left = add("t_east_left", arc({box_west, kYEast}, kEast, 13.5, 90, +1), N, N, false);
  const int n_right =
      add("t_north_right", arc({x_south_lane, cy + half}, kSouth, 10.0, 90, -1), N, W, true);
  const int n_straight =
      add("t_north_straight", straight({x_south_lane, cy + half}, {x_south_lane, cy - half}), N, N,
          false);
  const int s_left =
      add("t_south_left", arc({x_north_lane, cy - half}, kNorth, 13.5, 90, +1), N, N, false);
  // MetaDrive lines the northbound through road (broken on its left, the kerb on its right).
  const int s_straight =
      add("t_south_straight", straight({x_north_lane, cy - half}, {x_north_lane, cy + half}),
          metadrive_lines ? B : N, metadrive_lines ? W : N, metadrive_lines);
  net->connect(aisle_end, e_right);
  net->connect(aisle_end, e_left);
  net->connect(e_right, south_out);
  net->connect(e_left, north_out);
  net->connect(north_in, n_right);
  net->connect(north_in, n_straight);
  net->connect(n_right, aisle_start);
  net->connect(n_straight, south_out);
  net->connect(south_in, s_left);
  net->connect(south_in, s_straight);
  net->connect(s_left, aisle_start);
  net->connect(s_straight, north_out);

  // The aisle and the through road of the T have the right of way over turning traffic.
  for (const Road& r : net->roads())
    if (r.name.rfind("aisle_", 0) == 0 || r.name.rfind("t_north_straight", 0) == 0 ||
        r.name.rfind("t_south_straight", 0) == 0)
      net->mutable_road(r.id).priority = 1;
  for (int id : {west_in, north_in, south_in}) {
    Road& r = net->mutable_road(id);
    r.spawn = true;
    r.single_spawn_slot = true;
  }
  net->mutable_road(west_in).spawn_from = 10.0;  // the road from the origin (spawn_from)
  for (int id : {west_out, north_out, south_out}) net->mutable_road(id).destination = true;
}

std::shared_ptr<const RoadNetwork> build_parking_lot_first() {
  auto net = std::make_shared<RoadNetwork>("parking_lot");
  const auto Y = LineType::kContinuousYellow;
  const auto W = LineType::kContinuousWhite;
  const auto B = LineType::kBroken;
  const auto N = LineType::kNone;

  auto add = [&](const std::string& name, std::vector<Lane> lanes, LineType left, LineType right,
                 bool sidewalk) {
    return add_lot_road(*net, name, std::move(lanes), left, right, sidewalk);
  };

  // Entrance / exit on the west side.
  const int west_in = add("west_in", straight({0, kYEast}, {20, kYEast}), Y, W, true);
  const int west_out = add("west_out", straight({20, kYWest}, {0, kYWest}), Y, W, true);

  // Aisle segments between consecutive joints.
  const std::array<double, 4> space_x = {24.0, 27.5, 31.0, 34.5};
  const std::vector<double> cuts = {20.0, 23.5, 27.0, 28.0, 30.5, 31.5, 35.0, 38.5, 42.5};
  std::map<double, int> east_ending_at, east_starting_at, west_ending_at, west_starting_at;
  east_ending_at[20.0] = west_in;
  west_starting_at[20.0] = west_out;
  int prev_east = west_in;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const int e = add("aisle_east_" + std::to_string(i),
                      straight({cuts[i], kYEast}, {cuts[i + 1], kYEast}), B, W, false);
    net->connect(prev_east, e);
    prev_east = e;
    east_starting_at[cuts[i]] = e;
    east_ending_at[cuts[i + 1]] = e;
  }
  std::vector<int> west_segments(cuts.size() - 1);
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    west_segments[i] = add("aisle_west_" + std::to_string(i),
                           straight({cuts[i + 1], kYWest}, {cuts[i], kYWest}), B, W, false);
    west_starting_at[cuts[i + 1]] = west_segments[i];
    west_ending_at[cuts[i]] = west_segments[i];
  }
  for (size_t i = west_segments.size(); i-- > 1;)
    net->connect(west_segments[i], west_segments[i - 1]);
  net->connect(west_segments[0], west_out);

  // Parking spaces.
  for (int k = 0; k < 8; ++k) {
    const bool north_side = k >= 4;  // spaces 5-8
    const double x = space_x[k % 4];
    const std::string name = "space_" + std::to_string(k + 1);
    const double y_mouth = north_side ? 4.0 : -7.5;  // where the space meets its arcs
    const double y_back = north_side ? y_mouth + kSpaceLength : y_mouth - kSpaceLength;
    Road in, out;
    in.name = name + "_in";
    in.lanes = straight({x, y_mouth}, {x, y_back});
    set_lines(in.lanes, W, N, W);
    in.zone = k;
    in.zone_entry = true;
    in.destination = true;
    in.success_s = 3.0;  // parked once at least 3 m into the space
    out.name = name + "_out";
    out.lanes = straight({x, y_back}, {x, y_mouth});
    set_lines(out.lanes, W, N, W);
    out.zone = k;
    out.spawn = true;
    out.single_spawn_slot = true;
    const int in_id = net->add_road(std::move(in));
    const int out_id = net->add_road(std::move(out));
    const double outof = north_side ? kSouth : kNorth;
    // The near lane is the one on the space's side of the centre line.
    const double near_y = north_side ? kYWest : kYEast, far_y = north_side ? kYEast : kYWest;
    const double near_heading = north_side ? kWest : kEast;
    const double far_heading = north_side ? kEast : kWest;
    // Enter from the near lane: a right turn of radius 4 that starts 4 m before the space.
    const double near_start_x = north_side ? x + kArc : x - kArc;
    const int near_in = add(name + "_enter_near",
                            arc({near_start_x, near_y}, near_heading, kArc, 90, -1), N, N, false);
    net->connect(north_side ? west_ending_at.at(near_start_x) : east_ending_at.at(near_start_x),
                 near_in);
    net->connect(near_in, in_id);
    // Enter from the far lane: a left turn of radius 4, then straight across the near lane.
    const double far_start_x = north_side ? x - kArc : x + kArc;
    const int far_arc = add(name + "_enter_far_turn",
                            arc({far_start_x, far_y}, far_heading, kArc, 90, +1), N, N, false);
    const Vec2 far_arc_end = net->road(far_arc).lanes[0].end();
    const int far_cross =
        add(name + "_enter_far_cross", straight(far_arc_end, {x, y_mouth}), N, N, false);
    net->connect(north_side ? east_ending_at.at(far_start_x) : west_ending_at.at(far_start_x),
                 far_arc);
    net->connect(far_arc, far_cross);
    net->connect(far_cross, in_id);
    // Leave onto the near lane: a right turn of radius 4.
    const int near_out =
        add(name + "_leave_near", arc({x, y_mouth}, outof, kArc, 90, -1), N, N, false);
    const double near_end_x = north_side ? x - kArc : x + kArc;
    net->connect(out_id, near_out);
    net->connect(near_out,
                 north_side ? west_starting_at.at(near_end_x) : east_starting_at.at(near_end_x));
    // Leave onto the far lane: straight across the near lane, then a left turn of radius 4.
    const Vec2 cross_end{x, north_side ? kYWest + 0.5 : kYEast - 0.5};
    const int far_out_cross =
        add(name + "_leave_far_cross", straight({x, y_mouth}, cross_end), N, N, false);
    const int far_out =
        add(name + "_leave_far_turn", arc(cross_end, outof, kArc, 90, +1), N, N, false);
    const double far_end_x = north_side ? x + kArc : x - kArc;
    net->connect(out_id, far_out_cross);
    net->connect(far_out_cross, far_out);
    net->connect(far_out,
                 north_side ? east_starting_at.at(far_end_x) : west_starting_at.at(far_end_x));
  }

  add_parking_t_junction(*net, prev_east, west_segments.back(), west_in, west_out, false);
  net->finalize();
  return net;
}

void ParkingLotRules::reset(const RoadNetwork& net) { holder_.assign(net.num_zone_entries(), -1); }

bool ParkingLotRules::spawns_first(const RoadNetwork& net, const SpawnSlot& slot) const {
  return net.road(slot.road).zone >= 0;
}

void ParkingLotRules::destinations(const RoadNetwork& net, int road, std::vector<int>& out) const {
  out.clear();
  const bool from_space = net.road(road).zone >= 0;
  for (int d : net.reachable_destinations(road)) {
    const Road& r = net.road(d);
    // From a space: any exit. From an entrance: a space that nobody else is heading for.
    if (from_space ? !r.zone_entry : r.zone_entry && holder_[r.zone] < 0) out.push_back(d);
  }
}

void ParkingLotRules::on_destination(const RoadNetwork& net, int destination, AgentId id) {
  const Road& r = net.road(destination);
  if (!r.zone_entry) return;
  if (holder_[r.zone] >= 0)
    throw std::invalid_argument("parking space " + std::to_string(r.zone + 1) +
                                " is already the destination of agent " +
                                std::to_string(holder_[r.zone]));
  holder_[r.zone] = id;
}

bool ParkingLotRules::may_respawn(const RoadNetwork& net, const SpawnSlot& slot) const {
  // A space that an entrance agent is heading for is not spawned into.
  const int space = net.road(slot.road).zone;
  return space < 0 || holder_[space] < 0;
}

void ParkingLotRules::on_end(const RoadNetwork& net, const AgentState& agent) {
  const Road& dest = net.road(agent.destination);
  if (dest.zone_entry && holder_[dest.zone] == agent.id) holder_[dest.zone] = -1;
}

namespace {

SceneSpec parking_lot_spec() {
  SceneSpec spec;
  spec.name = "parking_lot";
  spec.order = 4;
  spec.default_agents = 10;
  spec.observation_size = 91;
  // Out of road: off every lane, the yellow line or the sidewalk; the white lines of the
  // aisle and the spaces are crossed on the way in and out.
  spec.white_line_out_of_road = false;
  spec.metadrive_out_of_road.white_line = false;  // MultiAgentParkingLotEnv._is_out_of_road
  spec.allow_reverse = true;
  spec.build_network = [](int version) {
    return version >= 2 ? build_parking_lot_metadrive() : build_parking_lot_first();
  };
  spec.make_rules = [](const SceneConfig&) { return std::make_unique<ParkingLotRules>(); };
  return spec;
}

const SceneRegistration kRegistration(parking_lot_spec());

}  // namespace

}  // namespace copo::sim
