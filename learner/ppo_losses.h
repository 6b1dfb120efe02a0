#pragma once
// PPO losses with their gradients with respect to the network outputs (the networks' backward
// passes take it from there):
//   policy:  mean[-min(rho A, clip(rho, 1-eps, 1+eps) A)] + beta mean KL(pi_old || pi),
//            rho = exp(log pi(a|o) - log pi_behaviour(a|o));
//   value:   mean[max((V - R)^2, (V_old + clip(V - V_old, +-c) - R)^2)].
#include "common/rl/gaussian_policy.h"

namespace copo::learner {

struct PolicyLossStats {
  double loss = 0;       // the minibatch loss
  double surrogate = 0;  // mean of min(rho A, clip(rho) A)
  double mean_kl = 0;
  double clip_fraction = 0;  // samples whose clipped term is the active one
};

// out / old_out: (2A x B) outputs of the current and the old policy; actions (A x B);
// logp_behaviour, advantages: (B). Writes dL/d(out) to d_out. With `weights` (B, constants) each
// sample's surrogate term is scaled by its weight: decoupled PPO, where logp_behaviour is then a
// proximal policy's and the weight pi_proximal / pi_behaviour.
template <typename S>
PolicyLossStats ppo_policy_loss(const Mat<S>& out, const Mat<S>& old_out, const Mat<S>& actions,
                                const Vec<S>& logp_behaviour, const Vec<S>& advantages, double clip,
                                double kl_coef, Mat<S>& d_out, const Vec<S>* weights = nullptr) {
  const int a_dim = static_cast<int>(actions.rows());
  const int n = static_cast<int>(actions.cols());
  const Vec<S> logp = gaussian_log_prob<S>(out, actions);
  const Vec<S> kl = gaussian_kl<S>(old_out, out, a_dim);
  d_out.setZero(out.rows(), n);
  PolicyLossStats st;
  const S inv_n = S(1) / S(n);
  for (int j = 0; j < n; ++j) {
    const S rho = std::exp(logp(j) - logp_behaviour(j));
    const S adv = weights ? (*weights)(j)*advantages(j) : advantages(j);
    const S clipped = std::min(std::max(rho, S(1 - clip)), S(1 + clip));
    const S unclipped_term = rho * adv, clipped_term = clipped * adv;
    // d surrogate / d logp: rho A when the unclipped term is the minimum (or the ratio is inside
    // the clip range), 0 when the clipped constant is.
    S d_logp;
    if (unclipped_term <= clipped_term) {
      d_logp = -rho * adv;
      st.surrogate += static_cast<double>(unclipped_term);
    } else {
      d_logp = (rho > S(1 - clip) && rho < S(1 + clip)) ? -rho * adv : S(0);
      st.surrogate += static_cast<double>(clipped_term);
      st.clip_fraction += 1.0;
    }
    for (int k = 0; k < a_dim; ++k) {
      const S mean = out(k, j), log_std = out(a_dim + k, j);
      const S inv_var = std::exp(S(-2) * log_std);
      const S diff = actions(k, j) - mean;
      // d logp / d mean = (a - mu) / var; d logp / d log_std = (a - mu)^2 / var - 1.
      S d_mean = d_logp * diff * inv_var;
      S d_log_std = d_logp * (diff * diff * inv_var - S(1));
      // d KL(old || new) / d mean = (mu - mu_old) / var; / d log_std = 1 - (var_old + dmu^2) / var.
      const S m0 = old_out(k, j), var0 = std::exp(S(2) * old_out(a_dim + k, j));
      d_mean += S(kl_coef) * (mean - m0) * inv_var;
      d_log_std += S(kl_coef) * (S(1) - (var0 + (m0 - mean) * (m0 - mean)) * inv_var);
      d_out(k, j) = d_mean * inv_n;
      d_out(a_dim + k, j) = d_log_std * inv_n;
    }
    st.mean_kl += static_cast<double>(kl(j));
  }
  st.surrogate /= n;
  st.mean_kl /= n;
  st.clip_fraction /= n;
  st.loss = -st.surrogate + kl_coef * st.mean_kl;
  return st;
}

// values, old_values, targets: (B). Writes dL/dV to d_values; returns the loss.
template <typename S>
double clipped_value_loss(const Vec<S>& values, const Vec<S>& old_values, const Vec<S>& targets,
                          double vf_clip, Vec<S>& d_values) {
  const int n = static_cast<int>(values.size());
  d_values.setZero(n);
  double loss = 0.0;
  for (int j = 0; j < n; ++j) {
    const S delta = values(j) - old_values(j);
    const S clipped_delta = std::min(std::max(delta, S(-vf_clip)), S(vf_clip));
    const S e1 = values(j) - targets(j);
    const S e2 = old_values(j) + clipped_delta - targets(j);
    if (e1 * e1 >= e2 * e2) {
      loss += static_cast<double>(e1 * e1);
      d_values(j) = S(2) * e1 / S(n);
    } else {
      loss += static_cast<double>(e2 * e2);
      d_values(j) = (std::abs(delta) < S(vf_clip)) ? S(2) * e2 / S(n) : S(0);
    }
  }
  return loss / n;
}

}  // namespace copo::learner
