#include "learner/gae.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/random.h"

namespace copo::learner {
namespace {

// The definition, summed directly: A_t = sum_{k >= 0} (gamma lambda)^k delta_{t+k}.
std::vector<double> reference_gae(const std::vector<double>& r, const std::vector<double>& v,
                                  double bootstrap, double gamma, double lambda) {
  const size_t n = r.size();
  std::vector<double> adv(n, 0.0);
  for (size_t t = 0; t < n; ++t) {
    double weight = 1.0;
    for (size_t k = t; k < n; ++k) {
      const double next = k + 1 < n ? v[k + 1] : bootstrap;
      adv[t] += weight * (r[k] + gamma * next - v[k]);
      weight *= gamma * lambda;
    }
  }
  return adv;
}

TEST(Gae, MatchesDirectSum) {
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const size_t n = 1 + rng.uniform_int(60);
    std::vector<double> r(n), v(n), adv(n), tgt(n);
    for (size_t i = 0; i < n; ++i) {
      r[i] = rng.uniform(-1, 1);
      v[i] = rng.uniform(-5, 5);
    }
    const bool terminated = trial % 2 == 0;  // ended: bootstrap 0; cut: value of the last obs
    const double bootstrap = terminated ? 0.0 : rng.uniform(-5, 5);
    const double gamma = trial % 3 == 0 ? 1.0 : 0.99, lambda = 0.95;
    compute_gae<double>(r, v, bootstrap, gamma, lambda, adv, tgt);
    const auto ref = reference_gae(r, v, bootstrap, gamma, lambda);
    for (size_t i = 0; i < n; ++i) {
      ASSERT_NEAR(adv[i], ref[i], 1e-10);
      ASSERT_NEAR(tgt[i], ref[i] + v[i], 1e-10);
    }
  }
}

TEST(Gae, TerminalStepAndLambdaOne) {
  // One terminal step: A = r - V.
  std::vector<float> r = {10.0f}, v = {2.0f}, adv(1), tgt(1);
  compute_gae<float>(r, v, 0.0f, 0.99, 0.95, adv, tgt);
  EXPECT_FLOAT_EQ(adv[0], 8.0f);
  EXPECT_FLOAT_EQ(tgt[0], 10.0f);
  // lambda = 1: targets are the discounted returns plus the discounted bootstrap.
  std::vector<double> r3 = {1, 2, 3}, v3 = {0.5, -1, 4}, a3(3), t3(3);
  compute_gae<double>(r3, v3, 7.0, 0.9, 1.0, a3, t3);
  EXPECT_NEAR(t3[0], 1 + 0.9 * 2 + 0.81 * 3 + 0.729 * 7, 1e-12);
  std::vector<double> wrong(2);
  EXPECT_THROW(compute_gae<double>(r3, v3, 0.0, 0.9, 1.0, wrong, t3), std::invalid_argument);
}

}  // namespace
}  // namespace copo::learner
