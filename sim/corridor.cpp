// Straight corridors along x for the Bottleneck and the Tollgate, built section by section.
#include "sim/scene_catalog.h"

namespace copo::sim {

Vec2 CorridorBuilder::point(double along, double slot) const {
  // Forward (+1) runs along +x with its lanes below the centre line y = -1.75; the opposite
  // direction (-1) runs along -x from the far end with its lanes above it.
  const double lateral = (slot + 0.5) * kLaneWidth;
  if (dir_ > 0) return {along, -1.75 - lateral};
  return {total_ - along, -1.75 + lateral};
}

int CorridorBuilder::section(const std::string& name, double from, double to,
                             const std::vector<double>& start_slot,
                             const std::vector<double>& end_slot, LineType left, LineType between,
                             LineType right) {
  Road road;
  road.name = prefix_ + name;
  bool fan = false;
  for (size_t k = 0; k < start_slot.size(); ++k) {
    road.lanes.push_back(
        Lane::straight_between(point(from, start_slot[k]), point(to, end_slot[k]), kLaneWidth));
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
