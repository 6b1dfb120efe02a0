#pragma once
// The local coordination factor (LCF) distribution of CoPO: parameters p (pre-tanh mean) and q
// (log std). mu = clip(tanh p, -1+1e-6, 1-1e-6), sigma = exp(clip(q, -20, 2)). Each new agent
// draws u ~ N(mu, sigma) once, clipped to [-1, 1]; its angle is phi = u * pi / 2 and its
// observation carries the feature (u + 1) / 2.
#include <algorithm>
#include <cmath>

#include "common/random.h"
#include "common/vec2.h"

namespace copo::learner {

struct LcfDistribution {
  double p = 0.0;
  double q = std::log(0.1);

  double mean() const { return std::clamp(std::tanh(p), -1.0 + 1e-6, 1.0 - 1e-6); }
  double stddev() const { return std::exp(std::clamp(q, -20.0, 2.0)); }
  double mean_degrees() const { return mean() * 90.0; }
  double stddev_degrees() const { return stddev() * 90.0; }
  // d mean / d p and d stddev / d q (zero where the clips are active).
  double dmean_dp() const {
    const double t = std::tanh(p);
    return (t > -1.0 + 1e-6 && t < 1.0 - 1e-6) ? 1.0 - t * t : 0.0;
  }
  double dstd_dq() const { return (q > -20.0 && q < 2.0) ? stddev() : 0.0; }

  double sample(Rng& rng) const { return std::clamp(rng.normal(mean(), stddev()), -1.0, 1.0); }
  static double angle(double u) { return u * 0.5 * kPi; }
  static float feature(double u) { return static_cast<float>((u + 1.0) * 0.5); }
};

}  // namespace copo::learner
