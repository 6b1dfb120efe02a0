#include "sim/lidar.h"

#include <algorithm>
#include <cmath>

#include "common/vec2.h"
#include "sim/fast_math.h"

namespace copo::sim {
namespace {}  // namespace

Obstacle Obstacle::box(double x, double y, double heading, double length, double width) {
  Obstacle o;
  o.x = x;
  o.y = y;
  o.cos_h = std::cos(heading);
  o.sin_h = std::sin(heading);
  o.half_length = 0.5 * length;
  o.half_width = 0.5 * width;
  o.radius = std::hypot(o.half_length, o.half_width);
  return o;
}

Lidar::Lidar(int num_rays, double range)
    : num_rays_(num_rays), range_(range), step_(2.0 * kPi / num_rays) {
  cos_i_.resize(num_rays);
  sin_i_.resize(num_rays);
  for (int i = 0; i < num_rays; ++i) {
    cos_i_[i] = std::cos(i * step_);
    sin_i_[i] = std::sin(i * step_);
  }
}

void Lidar::scan(double x, double y, double heading, std::span<const Obstacle> obstacles, int skip,
                 float* out) const {
  const int n = num_rays_;
  // Work in distances; normalise at the end.
  double dist[512];
  double* d = dist;
  std::vector<double> heap;
  if (n > 512) {
    heap.resize(n);
    d = heap.data();
  }
  std::fill(d, d + n, range_);
  const double ch = std::cos(heading), sh = std::sin(heading);
  constexpr double kMargin = 1e-3;  // radians added to each candidate interval
  for (int k = 0; k < static_cast<int>(obstacles.size()); ++k) {
    if (k == skip) continue;
    const Obstacle& o = obstacles[k];
    const double dx = o.x - x, dy = o.y - y;
    const double dist2 = dx * dx + dy * dy;
    const double reach = range_ + o.radius;
    if (dist2 >= reach * reach) continue;
    // Rays i in [lo, hi] (mod n) can hit the bounding circle.
    int lo, hi;
    if (dist2 <= o.radius * o.radius) {
      lo = 0;
      hi = n - 1;
    } else {
      // Bearing relative to the heading, counter-clockwise; rays sit at -i * step.
      const double bearing = fast_atan2(dy * ch - dx * sh, dx * ch + dy * sh);
      const double half = fast_atan2(o.radius, std::sqrt(dist2 - o.radius * o.radius)) + kMargin;
      lo = static_cast<int>(std::ceil((-bearing - half) / step_));
      hi = static_cast<int>(std::floor((-bearing + half) / step_));
      if (hi - lo >= n) {
        lo = 0;
        hi = n - 1;
      }
    }
    // Ray origin in the rectangle's frame.
    const double ox = -dx * o.cos_h - dy * o.sin_h;
    const double oy = dx * o.sin_h - dy * o.cos_h;
    // Ray 0 direction in the rectangle's frame: angle heading - box heading.
    const double c0 = ch * o.cos_h + sh * o.sin_h;
    const double s0 = sh * o.cos_h - ch * o.sin_h;
    const double hx = o.half_length, hy = o.half_width;
    for (int j = lo; j <= hi; ++j) {
      const int i = ((j % n) + n) % n;
      // Rotate ray 0 clockwise by i steps.
      const double rx = c0 * cos_i_[i] + s0 * sin_i_[i];
      const double ry = s0 * cos_i_[i] - c0 * sin_i_[i];
      double t_near = 0.0, t_far = d[i];
      // Slab test on x then y; a zero component means the ray is parallel to that slab.
      if (std::abs(rx) < 1e-12) {
        if (ox < -hx || ox > hx) continue;
      } else {
        const double inv = 1.0 / rx;
        double t1 = (-hx - ox) * inv, t2 = (hx - ox) * inv;
        if (t1 > t2) std::swap(t1, t2);
        t_near = std::max(t_near, t1);
        t_far = std::min(t_far, t2);
        if (t_near > t_far) continue;
      }
      if (std::abs(ry) < 1e-12) {
        if (oy < -hy || oy > hy) continue;
      } else {
        const double inv = 1.0 / ry;
        double t1 = (-hy - oy) * inv, t2 = (hy - oy) * inv;
        if (t1 > t2) std::swap(t1, t2);
        t_near = std::max(t_near, t1);
        t_far = std::min(t_far, t2);
        if (t_near > t_far) continue;
      }
      d[i] = t_near;
    }
  }
  const double inv_range = 1.0 / range_;
  for (int i = 0; i < n; ++i) out[i] = static_cast<float>(std::clamp(d[i] * inv_range, 0.0, 1.0));
}

}  // namespace copo::sim
