#pragma once
// The sidewalks beyond a network's kSide lines, as MetaDrive 0.2.5 builds their bodies
// (MetaDriveLane.construct_sidewalk): along the lane, one box per 3 m (the last one to the end;
// none on a lane shorter than 3 m), 3 m wide, from 0.6 m to 3.6 m beyond the line; on an arc a
// box is its chord scaled by (1 - 0.6 / r) on the inside of the turn and by
// (1 + 3 / r)(1 + 0.6 / r) on the outside. A vehicle whose footprint overlaps one is off the road
// (crash_sidewalk). Immutable once built; queries are const.
#include <vector>

#include "common/vec2.h"
#include "sim/road_network.h"

namespace copo::sim {

class Sidewalks {
 public:
  explicit Sidewalks(const RoadNetwork& net);

  // Whether the rectangle centred at (x, y) with this heading and half extents overlaps a body.
  bool touches(double x, double y, double heading, double half_length, double half_width) const;
  int num_bodies() const { return static_cast<int>(boxes_.size()); }

  struct Box {
    Vec2 centre, axis;  // axis: unit vector along the box's length
    double half_length = 0, half_width = 0;
  };
  const std::vector<Box>& boxes() const { return boxes_; }

 private:
  std::vector<Box> boxes_;
  // Uniform grid over the bodies' bounds; each cell lists the boxes that may touch it.
  double cell_ = 8.0;
  double min_x_ = 0, min_y_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;
};

}  // namespace copo::sim
