#pragma once
// Rays in the ground plane against the painted lines of a road network: the "side detector"
// (continuous lines: road edges and centre lines) and the "lane-line detector" (all lines).
// Same ray convention as the lidar: ray i at heading - i * 360/n degrees, value = distance /
// range, 1 when nothing is hit. Lines are seen as MetaDrive 0.2.5 builds their bodies
// (line_bodies): boxes 0.075 m wide, continuous lines in 4 m chords, broken lines as 1.5 m dashes
// every 3 m; or, for older runs, as zero-width lines with broken ones solid.
#include <vector>

#include "common/vec2.h"
#include "sim/road_network.h"

namespace copo::sim {

class LineDetector {
 public:
  // continuous_only: only continuous white and yellow lines are seen. line_bodies: MetaDrive's
  // line bodies (above) instead of zero-width solid lines.
  LineDetector(const RoadNetwork& network, bool continuous_only, bool line_bodies = true);

  void scan(double x, double y, double heading, int num_rays, double range, float* out) const;
  int num_segments() const { return static_cast<int>(segments_.size()); }

 private:
  struct Segment {
    Vec2 a, b;
  };
  std::vector<Segment> segments_;
  // Uniform grid over the network's bounds; each cell lists the segments that touch it.
  double cell_ = 10.0;
  double min_x_ = 0, min_y_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;
  mutable std::vector<int> stamp_;  // per segment: last query that visited it
  mutable int query_ = 0;
  // cos / sin of i * 2 pi / n for the ray counts seen so far (n -> table).
  mutable int table_rays_ = 0;
  mutable std::vector<double> cos_i_, sin_i_;
};

}  // namespace copo::sim
