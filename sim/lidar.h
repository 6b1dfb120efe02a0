#pragma once
// 2-D lidar in the ground plane against oriented rectangles (vehicle footprints, toll booths).
// Ray i points at heading - i * 360/n degrees (clockwise seen from above, ray 0 straight ahead);
// each value is hit distance / range, 1 when nothing is hit.
//
// Speed: instead of intersecting every ray with every obstacle, each obstacle within range is
// turned into the interval of ray indices its bounding circle covers, and only those rays are
// intersected with its rectangle.
#include <span>
#include <vector>

namespace copo::sim {

struct Obstacle {
  double x = 0, y = 0;          // centre
  double cos_h = 1, sin_h = 0;  // orientation of the rectangle's long (x) axis
  double half_length = 0, half_width = 0;
  double radius = 0;  // bounding circle, sqrt(hl^2 + hw^2)
  static Obstacle box(double x, double y, double heading, double length, double width);
};

class Lidar {
 public:
  Lidar(int num_rays, double range);
  int num_rays() const { return num_rays_; }
  double range() const { return range_; }

  // Scans from (x, y) facing `heading` against every obstacle but `skip` (the ego's own index,
  // or -1). Writes num_rays() values to `out`.
  void scan(double x, double y, double heading, std::span<const Obstacle> obstacles, int skip,
            float* out) const;

 private:
  int num_rays_;
  double range_;
  double step_;                        // radians between rays
  std::vector<double> cos_i_, sin_i_;  // cos/sin of i * step
};

}  // namespace copo::sim
