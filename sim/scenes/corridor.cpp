// Straight corridors along x for the Bottleneck and the Tollgate, built section by section.
#include "sim/scenes/corridor.h"

#include "sim/scene_catalog.h"

namespace copo::sim {

Vec2 CorridorBuilder::point(double x, double slot) const {
  const double lateral = (slot + 0.5) * kLaneWidth;
  return {x, dir_ > 0 ? -1.75 - lateral : -1.75 + lateral};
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
  road.sidewalk_right = true;
  road.arm = dir_ > 0 ? 0 : 1;
  const int id = net_.add_road(std::move(road));
  if (last_ >= 0) net_.connect(last_, id);
  last_ = id;
  return id;
}

}  // namespace copo::sim
