#pragma once
// The pieces of CoPO's first-order LCF meta-gradient (copo.md, "LCF update"):
//   g1 = grad_theta of the clipped surrogate with the standardised global advantage, at the
//        updated policy theta_new;
//   g2 = grad_theta of mean log pi_theta_old(a | o), at the behaviour policy theta_old;
//   s  = g1 . g2, and the LCF parameters ascend s * d mean(A_hat) / d(p, q).
#include <utility>
#include <vector>

#include "common/nn/mlp.h"
#include "learner/ppo_losses.h"

namespace copo::learner {

// d/d(out) of sum_j w_j log pi(a_j | o_j) / n for the outputs `out` of batch columns
// [begin, begin + out.cols()) (w_j = 1 when `weights` is empty; n the whole batch's size).
template <typename S>
void log_prob_output_gradient(const Mat<S>& out, const Mat<S>& actions, const Vec<S>& weights,
                              int begin, int n, Mat<S>& d) {
  const int cols = static_cast<int>(out.cols()), a_dim = static_cast<int>(actions.rows());
  d.resize(out.rows(), cols);
  for (int c = 0; c < cols; ++c) {
    const int j = begin + c;
    // w = 1 keeps the unweighted gradient bit for bit what it was before weights existed.
    const S w = weights.size() == 0 ? S(1) : weights(j);
    for (int k = 0; k < a_dim; ++k) {
      const S inv_var = std::exp(S(-2) * out(a_dim + k, c));
      const S diff = actions(k, j) - out(k, c);
      d(k, c) = w * diff * inv_var / S(n);
      d(a_dim + k, c) = w * (diff * diff * inv_var - S(1)) / S(n);
    }
  }
}

// Gradient of mean_i w_i log pi(a_i | o_i) in the policy's parameters (w_i = 1 when `weights` is
// empty).
template <typename S>
std::vector<S> weighted_log_prob_gradient(nn::Mlp<S> policy, const Mat<S>& obs,
                                          const Mat<S>& actions, const Vec<S>& weights = {}) {
  typename nn::Mlp<S>::Workspace ws;
  policy.zero_grad();
  const Mat<S> out = policy.forward(obs, ws);
  Mat<S> d;
  log_prob_output_gradient<S>(out, actions, weights, 0, static_cast<int>(obs.cols()), d);
  policy.backward(d, ws);
  return {policy.grads().begin(), policy.grads().end()};
}

template <typename S>
std::vector<S> mean_log_prob_gradient(const nn::Mlp<S>& policy, const Mat<S>& obs,
                                      const Mat<S>& actions) {
  return weighted_log_prob_gradient<S>(policy, obs, actions);
}

// Gradient of the mean clipped surrogate min(rho A, clip(rho) A) (the quantity maximised).
template <typename S>
std::vector<S> surrogate_gradient(nn::Mlp<S> policy, const Mat<S>& obs, const Mat<S>& actions,
                                  const Vec<S>& logp_behaviour, const Vec<S>& advantages,
                                  double clip) {
  typename nn::Mlp<S>::Workspace ws;
  policy.zero_grad();
  const Mat<S> out = policy.forward(obs, ws);
  Mat<S> d_out;
  ppo_policy_loss<S>(out, out, actions, logp_behaviour, advantages, clip, 0.0, d_out);
  policy.backward(d_out, ws);
  std::vector<S> g(policy.grads().begin(), policy.grads().end());
  for (S& x : g) x = -x;  // the loss is the negative surrogate
  return g;
}

template <typename S>
double dot(const std::vector<S>& a, const std::vector<S>& b) {
  double s = 0.0;
  for (size_t i = 0; i < a.size(); ++i) s += static_cast<double>(a[i]) * static_cast<double>(b[i]);
  return s;
}

// s = g1 . g2.
template <typename S>
double lcf_meta_scale(const nn::Mlp<S>& old_policy, const nn::Mlp<S>& new_policy, const Mat<S>& obs,
                      const Mat<S>& actions, const Vec<S>& logp_behaviour,
                      const Vec<S>& global_advantages, double clip) {
  return dot(
      surrogate_gradient<S>(new_policy, obs, actions, logp_behaviour, global_advantages, clip),
      mean_log_prob_gradient<S>(old_policy, obs, actions));
}

// The per-sample variant (lcf_gradient: "per_sample"). One gradient step of the policy on the
// coordinated advantage moves theta by alpha * grad mean_j[A_hat_j(Phi) log pi_old(a_j | o_j)],
// so by the chain rule dJ_G(theta_new)/dPhi = alpha * g1 . grad mean_j[dA_hat_j/dPhi log pi_old]
// exactly. The product of means s * d mean(A_hat)/dPhi equals it only when every sample has the
// same grad log pi; otherwise it drops the correlation between a sample's weight and its
// gradient, and s (g2 has mean zero over actions drawn from pi_old) is mostly noise.
// Returns {dJ/dmu, dJ/dsigma} / alpha given g1 and the per-sample dA_hat_j/dmu and dA_hat_j/dsigma.
template <typename S>
std::pair<double, double> per_sample_lcf_gradient(const std::vector<S>& g1,
                                                  const nn::Mlp<S>& old_policy, const Mat<S>& obs,
                                                  const Mat<S>& actions, const Vec<S>& d_mu,
                                                  const Vec<S>& d_sigma) {
  return {dot(g1, weighted_log_prob_gradient<S>(old_policy, obs, actions, d_mu)),
          dot(g1, weighted_log_prob_gradient<S>(old_policy, obs, actions, d_sigma))};
}

}  // namespace copo::learner
