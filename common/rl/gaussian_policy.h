#pragma once
// The diagonal Gaussian policy head: the policy network's output per sample is
// [mean (A values), log std (A values)] with a state-dependent log std. Actions are unsquashed;
// the simulator clips them. All functions work on batches stored as columns.
#include <Eigen/Dense>
#include <cmath>

#include "common/random.h"

namespace copo::learner {

template <typename S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;

inline constexpr double kHalfLog2Pi = 0.91893853320467274178;

// log pi(a | o) per sample: out is (2A x B), actions (A x B).
template <typename S>
Vec<S> gaussian_log_prob(const Mat<S>& out, const Mat<S>& actions) {
  const int a_dim = static_cast<int>(actions.rows());
  const auto mean = out.topRows(a_dim);
  const auto log_std = out.bottomRows(a_dim);
  const Mat<S> z = (actions - mean).array() * (-log_std.array()).exp();
  return (S(-0.5) * z.array().square() - log_std.array() - S(kHalfLog2Pi))
      .colwise()
      .sum()
      .transpose();
}

// Draws one action from the head's output column `out` ([mean (dims), log std (dims)]) into
// `action` and returns its log-probability; one standard normal draw per component, in order.
// S is the precision exp() runs in: training samples in double; evaluation in float, in which
// every committed test figure was evaluated.
template <typename S, typename Column>
double sample_gaussian(const Column& out, int dims, Rng& rng, float* action) {
  double logp = 0.0;
  for (int k = 0; k < dims; ++k) {
    const S mean = out(k), log_std = out(dims + k);
    const double eps = rng.normal();
    action[k] = static_cast<float>(mean + std::exp(log_std) * eps);
    logp += -0.5 * eps * eps - log_std - kHalfLog2Pi;
  }
  return logp;
}

// KL(old || new) per sample for diagonal Gaussians.
template <typename S>
Vec<S> gaussian_kl(const Mat<S>& old_out, const Mat<S>& new_out, int a_dim) {
  const auto m0 = old_out.topRows(a_dim), l0 = old_out.bottomRows(a_dim);
  const auto m1 = new_out.topRows(a_dim), l1 = new_out.bottomRows(a_dim);
  const Mat<S> var0 = (S(2) * l0.array()).exp(), var1 = (S(2) * l1.array()).exp();
  return ((l1 - l0).array() + (var0.array() + (m0 - m1).array().square()) / (S(2) * var1.array()) -
          S(0.5))
      .colwise()
      .sum()
      .transpose();
}

// Entropy per sample.
template <typename S>
Vec<S> gaussian_entropy(const Mat<S>& out, int a_dim) {
  return (out.bottomRows(a_dim).array() + S(0.5 + kHalfLog2Pi)).colwise().sum().transpose();
}

}  // namespace copo::learner
