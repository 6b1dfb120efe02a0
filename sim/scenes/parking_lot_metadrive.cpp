// The Parking Lot's road network as MetaDrive 0.2.5 builds it (road network version 2). The aisle
// runs between two nodes, x = 20 (the entrance) and x = 38.5 (before the T-junction), with one
// lane per direction; every way into or out of a space is a chain of roads of its own between
// those nodes: along the aisle lane to where the space's arc starts, the arc (radius 4), and for
// the far lane a 3.5 m straight across the near one. None of them has lines, but the sidewalk
// edge of the arcs and spaces at the outer corners; the spaces have a continuous line on their
// left. Same spaces, positions and T-junction as the first network (parking_lot.cpp).
#include <array>
#include <string>

#include "sim/scene_catalog.h"
#include "sim/scenes/parking_lot.h"

namespace copo::sim {
namespace {

constexpr double kEast = 0.0, kWest = kPi, kNorth = 0.5 * kPi, kSouth = -0.5 * kPi;
constexpr double kYEast = -3.5, kYWest = 0.0;  // aisle lane centres either side of y = -1.75
constexpr double kWestNode = 20.0, kEastNode = 38.5;
constexpr double kArc = 4.0;
constexpr double kSpaceLength = 8.0;

class Builder {
 public:
  explicit Builder(RoadNetwork& net) : net_(net) {}

  int road(const std::string& name, std::vector<Lane> lanes, LineType left, LineType right) {
    Road r;
    r.name = name;
    r.lanes = std::move(lanes);
    set_lines(r.lanes, left, LineType::kNone, right);
    r.sidewalk_right = right == LineType::kContinuousWhite;
    return net_.add_road(std::move(r));
  }
  // A straight along an aisle lane, or -1 when it has no length (MetaDrive builds none then).
  int along(const std::string& name, double x0, double x1, double y) {
    if (x0 == x1) return -1;
    return road(name, {Lane::straight_between({x0, y}, {x1, y}, kLaneWidth)}, kNone, kNone);
  }
  int arc(const std::string& name, Vec2 start, double heading, int turn, LineType right) {
    RoadPen pen(start, heading, 1, kLaneWidth);
    return road(name, pen.arc(kArc, 90, turn), kNone, right);
  }
  int straight(const std::string& name, Vec2 a, Vec2 b) {
    return road(name, {Lane::straight_between(a, b, kLaneWidth)}, kNone, kNone);
  }
  // Connects a chain of roads (skipping the -1 of an empty straight) after `from`.
  void chain(int from, std::initializer_list<int> roads) {
    int prev = from;
    for (int r : roads) {
      if (r < 0) continue;
      net_.connect(prev, r);
      prev = r;
    }
    last_ = prev;
  }
  int last() const { return last_; }

  static constexpr LineType kNone = LineType::kNone;

 private:
  RoadNetwork& net_;
  int last_ = -1;
};

}  // namespace

std::shared_ptr<const RoadNetwork> build_parking_lot_metadrive() {
  auto net = std::make_shared<RoadNetwork>("parking_lot");
  const auto Y = LineType::kContinuousYellow;
  const auto W = LineType::kContinuousWhite;
  const auto B = LineType::kBroken;
  const auto N = LineType::kNone;
  Builder b(*net);

  const int west_in = b.road(
      "west_in", {Lane::straight_between({0, kYEast}, {kWestNode, kYEast}, kLaneWidth)}, Y, W);
  const int west_out = b.road(
      "west_out", {Lane::straight_between({kWestNode, kYWest}, {0, kYWest}, kLaneWidth)}, Y, W);
  const int aisle_east =
      b.road("aisle_east",
             {Lane::straight_between({kWestNode, kYEast}, {kEastNode, kYEast}, kLaneWidth)}, B, N);
  const int aisle_west =
      b.road("aisle_west",
             {Lane::straight_between({kEastNode, kYWest}, {kWestNode, kYWest}, kLaneWidth)}, B, N);
  const int aisle_east_end = b.road(
      "aisle_east_end",
      {Lane::straight_between({kEastNode, kYEast}, {kEastNode + 4.0, kYEast}, kLaneWidth)}, B, W);
  const int aisle_west_start = b.road(
      "aisle_west_start",
      {Lane::straight_between({kEastNode + 4.0, kYWest}, {kEastNode, kYWest}, kLaneWidth)}, B, W);
  net->connect(west_in, aisle_east);
  net->connect(aisle_east, aisle_east_end);
  net->connect(aisle_west_start, aisle_west);
  net->connect(aisle_west, west_out);

  // Spaces 1-4 on the -y side and 5-8 on the +y side, at these x.
  const std::array<double, 4> space_x = {24.0, 27.5, 31.0, 34.5};
  for (int k = 0; k < 8; ++k) {
    const bool north_side = k >= 4;
    const double x = space_x[k % 4];
    const std::string name = "space_" + std::to_string(k + 1);
    const double y_mouth = north_side ? 4.0 : -7.5, y_back = north_side ? 12.0 : -15.5;
    const double outof = north_side ? kSouth : kNorth;
    // The near lane is the one on the space's side of the centre line; it runs west on the north
    // side, east on the south side.
    const double near_y = north_side ? kYWest : kYEast, far_y = north_side ? kYEast : kYWest;
    const double near_heading = north_side ? kWest : kEast;
    const double far_heading = north_side ? kEast : kWest;
    const int near_from = north_side ? aisle_west_start : west_in;  // where the near lane starts
    const int far_from = north_side ? west_in : aisle_west_start;
    const double near_node = north_side ? kEastNode : kWestNode;
    const double far_node = north_side ? kWestNode : kEastNode;
    const double dir = north_side ? -1.0 : 1.0;  // the near lane's direction along x
    // The space whose near arc starts at the node stands at the corner: its arc and the space
    // have the sidewalk on their right; the space leaving straight onto its node likewise.
    const bool corner_in = x - dir * kArc == near_node;
    const bool corner_out = x + dir * kArc == far_node;
    Road in, out;
    in.name = name + "_in";
    in.lanes = {Lane::straight_between({x, y_mouth}, {x, y_back}, kLaneWidth)};
    set_lines(in.lanes, W, N, corner_in ? W : N);
    in.sidewalk_right = corner_in;
    in.zone = k;
    in.zone_entry = true;
    in.destination = true;
    in.success_s = 3.0;  // parked once at least 3 m into the space
    out.name = name + "_out";
    out.lanes = {Lane::straight_between({x, y_back}, {x, y_mouth}, kLaneWidth)};
    set_lines(out.lanes, N, N, corner_out ? W : N);
    out.sidewalk_right = corner_out;
    out.zone = k;
    out.spawn = true;
    out.single_spawn_slot = true;
    const int in_id = net->add_road(std::move(in));
    const int out_id = net->add_road(std::move(out));
    // In from the near lane: along it, then a right turn.
    const double near_start = x - dir * kArc;
    const int near_along = b.along(name + "_enter_near_along", near_node, near_start, near_y);
    const int near_turn =
        b.arc(name + "_enter_near", {near_start, near_y}, near_heading, -1, corner_in ? W : N);
    b.chain(near_from, {near_along, near_turn, in_id});
    // In from the far lane: along it, a left turn, then across the near lane.
    const double far_start = x + dir * kArc;
    const int far_along = b.along(name + "_enter_far_along", far_node, far_start, far_y);
    const int far_turn = b.arc(name + "_enter_far_turn", {far_start, far_y}, far_heading, +1, N);
    const Vec2 far_turn_end = net->road(far_turn).lanes[0].end();
    const int far_cross = b.straight(name + "_enter_far_cross", far_turn_end, {x, y_mouth});
    b.chain(far_from, {far_along, far_turn, far_cross, in_id});
    // Out onto the near lane: a right turn, then along it to its node.
    const int near_out = b.arc(name + "_leave_near", {x, y_mouth}, outof, -1, corner_out ? W : N);
    const double near_end = x + dir * kArc;
    const int near_out_along = b.along(name + "_leave_near_along", near_end, far_node, near_y);
    b.chain(out_id, {near_out, near_out_along});
    net->connect(b.last(), north_side ? west_out : aisle_east_end);
    // Out onto the far lane: across the near lane, a left turn, then along it to its node.
    const Vec2 cross_end{x, north_side ? kYWest + 0.5 : kYEast - 0.5};
    const int far_out_cross = b.straight(name + "_leave_far_cross", {x, y_mouth}, cross_end);
    const int far_out = b.arc(name + "_leave_far_turn", cross_end, outof, +1, N);
    const double far_end = x - dir * kArc;
    const int far_out_along = b.along(name + "_leave_far_along", far_end, near_node, far_y);
    b.chain(out_id, {far_out_cross, far_out, far_out_along});
    net->connect(b.last(), north_side ? aisle_east_end : west_out);
  }
  add_parking_t_junction(*net, aisle_east_end, aisle_west_start, west_in, west_out, true);
  net->mutable_road(west_in).line_split = 10.0;  // MetaDrive's 10 m lead-in road
  net->mark_road_edges_side();
  net->finalize();
  return net;
}

}  // namespace copo::sim
