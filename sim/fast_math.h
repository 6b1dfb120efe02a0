#pragma once
// Fast approximations for the sensors' hot loops.
#include <algorithm>
#include <cmath>

#include "common/vec2.h"

namespace copo::sim {

// atan2 with |error| < 1e-5 rad, several times faster than std::atan2; only used to pick the
// range of candidate rays, which is widened by a margin, so its error never drops a hit.
inline double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (mx == 0.0) return 0.0;
  const double a = mn / mx;
  const double s = a * a;
  // Minimax polynomial for atan on [0, 1].
  double r =
      ((((-0.0117212 * s + 0.05265332) * s - 0.11643287) * s + 0.19354346) * s - 0.33262347) * s +
      0.99997726;
  r *= a;
  if (ay > ax) r = 0.5 * kPi - r;
  if (x < 0) r = kPi - r;
  if (y < 0) r = -r;
  return r;
}

}  // namespace copo::sim
