#pragma once
// Small 2-D geometry on oriented rectangles (the Obstacle type of the lidar).
#include <cmath>

#include "sim/lidar.h"

namespace copo::sim {

// Separating-axis test for two oriented rectangles; touching counts as overlapping.
inline bool boxes_overlap(const Obstacle& a, const Obstacle& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  if (dx * dx + dy * dy > (a.radius + b.radius) * (a.radius + b.radius)) return false;
  const double axes[4][2] = {
      {a.cos_h, a.sin_h}, {-a.sin_h, a.cos_h}, {b.cos_h, b.sin_h}, {-b.sin_h, b.cos_h}};
  for (const auto& ax : axes) {
    const double centre = std::abs(dx * ax[0] + dy * ax[1]);
    const double ra = a.half_length * std::abs(a.cos_h * ax[0] + a.sin_h * ax[1]) +
                      a.half_width * std::abs(-a.sin_h * ax[0] + a.cos_h * ax[1]);
    const double rb = b.half_length * std::abs(b.cos_h * ax[0] + b.sin_h * ax[1]) +
                      b.half_width * std::abs(-b.sin_h * ax[0] + b.cos_h * ax[1]);
    if (centre > ra + rb) return false;
  }
  return true;
}

}  // namespace copo::sim
