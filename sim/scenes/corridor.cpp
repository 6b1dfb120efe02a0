// Straight corridors along x for the Bottleneck and the Tollgate, built section by section.
#include "sim/scenes/corridor.h"

#include <cmath>

#include "sim/scene_catalog.h"

namespace copo::sim {

Vec2 CorridorBuilder::point(double x, double slot) const {
  const double lateral = (slot + 0.5) * kLaneWidth;
  return {x, dir_ > 0 ? -1.75 - lateral : -1.75 + lateral};
}

int CorridorBuilder::add(Road road) {
  road.sidewalk_right = true;
  road.arm = dir_ > 0 ? 0 : 1;
  const int id = net_.add_road(std::move(road));
  ends_.push_back(id);
  return id;
}

int CorridorBuilder::section(const std::string& name, double x0, double x1,
                             const std::vector<double>& start_slot,
                             const std::vector<double>& end_slot, LineType left, LineType between,
                             LineType right) {
  Road road;
  road.name = prefix_ + name;
  bool fan = false;
  for (size_t k = 0; k < start_slot.size(); ++k) {
    road.lanes.push_back(
        Lane::straight_between(point(x0, start_slot[k]), point(x1, end_slot[k]), kLaneWidth));
    fan |= start_slot[k] != end_slot[k];
  }
  road.fan = fan;
  set_lines(road.lanes, left, between, right);
  const int id = add(std::move(road));
  for (int p : last_) net_.connect(p, id);
  last_ = std::move(ends_);
  ends_.clear();
  return id;
}

int CorridorBuilder::shift(const std::string& name, double x0, double x1, int through,
                           const std::vector<std::pair<int, int>>& moves, LineType left,
                           LineType edge) {
  const auto N = LineType::kNone;
  Road straight;
  straight.name = prefix_ + name;
  for (int k = 0; k < through; ++k)
    straight.lanes.push_back(Lane::straight_between(point(x0, k), point(x1, k), kLaneWidth));
  set_lines(straight.lanes, left, N, N);
  const int id = add(std::move(straight));
  for (int p : last_) net_.connect(p, id);
  // Each half of the S-curve covers half the length and half the lateral shift d: a chord of
  // an arc with radius R and angle a has R sin a = h and R (1 - cos a) = d.
  const double h = 0.5 * std::abs(x1 - x0);
  const double heading = dir_ > 0 ? 0.0 : kPi;
  for (size_t m = 0; m < moves.size(); ++m) {
    const auto [from, to] = moves[m];
    const double d = 0.5 * kLaneWidth * std::abs(to - from);
    const double radius = (h * h + d * d) / (2.0 * d);
    const double sweep_deg = std::asin(h / radius) / kDegToRad;
    // Towards a higher slot is away from the centre line: to the right of travel first.
    const int first_turn = to > from ? -1 : +1;
    const LineType right = m + 1 == moves.size() ? edge : N;
    RoadPen pen(point(x0, from), heading, 1, kLaneWidth);
    const std::string base = prefix_ + name + "_" + std::to_string(from) + "_" + std::to_string(to);
    int prev = -1;
    for (int half = 0; half < 2; ++half) {
      Road arc;
      arc.name = base + (half == 0 ? "_a" : "_b");
      arc.lanes = pen.arc(radius, sweep_deg, half == 0 ? first_turn : -first_turn);
      set_lines(arc.lanes, N, N, right);
      const int a = net_.add_road(std::move(arc));
      Road& r = net_.mutable_road(a);
      r.sidewalk_right = true;
      r.arm = dir_ > 0 ? 0 : 1;
      if (half == 0) {
        for (int p : last_) net_.connect(p, a);
      } else {
        net_.connect(prev, a);
        ends_.push_back(a);
      }
      prev = a;
    }
  }
  last_ = std::move(ends_);
  ends_.clear();
  return id;
}

}  // namespace copo::sim
