#pragma once
// The pieces of CoPO's first-order LCF meta-gradient (copo.md, "LCF update"):
//   g1 = grad_theta of the clipped surrogate with the standardised global advantage, at the
//        updated policy theta_new;
//   g2 = grad_theta of mean log pi_theta_old(a | o), at the behaviour policy theta_old;
//   s  = g1 . g2, and the LCF parameters ascend s * d mean(A_hat) / d(p, q).
#include <vector>

#include "common/nn/mlp.h"
#include "learner/ppo_losses.h"

namespace copo::learner {

// Gradient of mean_i log pi(a_i | o_i) in the policy's parameters.
template <typename S>
std::vector<S> mean_log_prob_gradient(nn::Mlp<S> policy, const Mat<S>& obs, const Mat<S>& actions) {
  typename nn::Mlp<S>::Workspace ws;
  policy.zero_grad();
  const Mat<S> out = policy.forward(obs, ws);
  const int n = static_cast<int>(obs.cols()), a_dim = static_cast<int>(actions.rows());
  Mat<S> d(out.rows(), n);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < a_dim; ++k) {
      const S inv_var = std::exp(S(-2) * out(a_dim + k, j));
      const S diff = actions(k, j) - out(k, j);
      d(k, j) = diff * inv_var / S(n);
      d(a_dim + k, j) = (diff * diff * inv_var - S(1)) / S(n);
    }
  }
  policy.backward(d, ws);
  return {policy.grads().begin(), policy.grads().end()};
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

// s = g1 . g2.
template <typename S>
double lcf_meta_scale(const nn::Mlp<S>& old_policy, const nn::Mlp<S>& new_policy, const Mat<S>& obs,
                      const Mat<S>& actions, const Vec<S>& logp_behaviour,
                      const Vec<S>& global_advantages, double clip) {
  const std::vector<S> g1 =
      surrogate_gradient<S>(new_policy, obs, actions, logp_behaviour, global_advantages, clip);
  const std::vector<S> g2 = mean_log_prob_gradient<S>(old_policy, obs, actions);
  double s = 0.0;
  for (size_t i = 0; i < g1.size(); ++i)
    s += static_cast<double>(g1[i]) * static_cast<double>(g2[i]);
  return s;
}

}  // namespace copo::learner
