#include "learner/ppo_losses.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/nn/mlp.h"
#include "common/random.h"

namespace copo::learner {
namespace {

using M = Mat<double>;
using V = Vec<double>;

struct PolicyBatch {
  M old_out, actions;
  V logp_behaviour, adv;
};

PolicyBatch make_batch(Rng& rng, int a_dim, int n) {
  PolicyBatch b;
  b.old_out = M::Random(2 * a_dim, n) * 0.5;
  b.actions = M(a_dim, n);
  for (int i = 0; i < b.actions.size(); ++i) b.actions(i) = rng.normal();
  // Behaviour log-probs a little off the old policy's, as with a stale actor.
  b.logp_behaviour = gaussian_log_prob<double>(b.old_out, b.actions);
  for (int j = 0; j < n; ++j) b.logp_behaviour(j) += rng.uniform(-0.1, 0.1);
  b.adv = V(n);
  for (int j = 0; j < n; ++j) b.adv(j) = rng.normal();
  return b;
}

TEST(GaussianPolicy, LogProbKlEntropyClosedForms) {
  M out(4, 1);
  out << 0.5, -1.0, std::log(2.0), std::log(0.5);
  M a(2, 1);
  a << 1.5, -1.0;
  // Independent normals: N(1.5; 0.5, 2) and N(-1; -1, 0.5).
  const double expected =
      (-0.5 * 0.25 - std::log(2.0) - kHalfLog2Pi) + (0.0 - std::log(0.5) - kHalfLog2Pi);
  EXPECT_NEAR(gaussian_log_prob<double>(out, a)(0), expected, 1e-12);
  EXPECT_NEAR(gaussian_kl<double>(out, out, 2)(0), 0.0, 1e-12);
  M other = out;
  other(0, 0) += 1.0;  // shift the first mean by 1: KL = 1 / (2 var) = 1 / 8
  EXPECT_NEAR(gaussian_kl<double>(out, other, 2)(0), 1.0 / 8.0, 1e-12);
  EXPECT_NEAR(gaussian_entropy<double>(out, 2)(0), 2 * (0.5 + kHalfLog2Pi), 1e-12);
}

// Sampling: the draws have the head's mean and std, and the returned log-probability is the
// closed form's at the drawn action (up to the float rounding of the stored action).
TEST(GaussianPolicy, SamplesHaveTheHeadsMomentsAndLogProb) {
  M out(4, 1);
  out << 0.5, -1.0, std::log(2.0), std::log(0.5);
  Rng rng(11);
  const int n = 200000;
  double sum[2] = {0, 0}, sq[2] = {0, 0};
  for (int i = 0; i < n; ++i) {
    float a[2];
    const double logp = sample_gaussian<double>(out.col(0), 2, rng, a);
    M am(2, 1);
    am << a[0], a[1];
    if (i < 100) EXPECT_NEAR(logp, gaussian_log_prob<double>(out, am)(0), 1e-5);
    for (int k = 0; k < 2; ++k) {
      sum[k] += a[k];
      sq[k] += double(a[k]) * a[k];
    }
  }
  const double mean[2] = {0.5, -1.0}, sd[2] = {2.0, 0.5};
  for (int k = 0; k < 2; ++k) {
    const double m = sum[k] / n, var = sq[k] / n - m * m;
    EXPECT_NEAR(m, mean[k], 4 * sd[k] / std::sqrt(n)) << k;
    EXPECT_NEAR(std::sqrt(var), sd[k], 0.01 * sd[k]) << k;
  }
  // The same draws in float give the same actions to float rounding.
  Rng r1(5), r2(5);
  float ad[2], af[2];
  sample_gaussian<double>(out.col(0), 2, r1, ad);
  const Eigen::MatrixXf outf = out.cast<float>();
  sample_gaussian<float>(outf.col(0), 2, r2, af);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(ad[k], af[k], 1e-5);
}

// dL/d(out) of the PPO loss (clipped surrogate + KL) against central finite differences.
TEST(PpoPolicyLoss, GradientMatchesFiniteDifferences) {
  Rng rng(11);
  const int a_dim = 2, n = 64;
  const PolicyBatch b = make_batch(rng, a_dim, n);
  const M out = b.old_out + M::Random(2 * a_dim, n) * 0.3;
  for (double kl_coef : {0.0, 1.0, 0.2}) {
    M d_out, scratch;
    const PolicyLossStats st = ppo_policy_loss<double>(out, b.old_out, b.actions, b.logp_behaviour,
                                                       b.adv, 0.3, kl_coef, d_out);
    EXPECT_GT(st.clip_fraction, 0.0);  // both branches are exercised
    EXPECT_LT(st.clip_fraction, 1.0);
    const double h = 1e-6;
    int checked = 0;
    const V logp = gaussian_log_prob<double>(out, b.actions);
    for (int j = 0; j < n; ++j) {
      const double rho = std::exp(logp(j) - b.logp_behaviour(j));
      if (std::abs(rho - 0.7) < 1e-3 || std::abs(rho - 1.3) < 1e-3) continue;  // at a kink
      for (int k = 0; k < 2 * a_dim; ++k) {
        M up = out, down = out;
        up(k, j) += h;
        down(k, j) -= h;
        const double fd = (ppo_policy_loss<double>(up, b.old_out, b.actions, b.logp_behaviour,
                                                   b.adv, 0.3, kl_coef, scratch)
                               .loss -
                           ppo_policy_loss<double>(down, b.old_out, b.actions, b.logp_behaviour,
                                                   b.adv, 0.3, kl_coef, scratch)
                               .loss) /
                          (2 * h);
        ASSERT_NEAR(d_out(k, j), fd, 1e-4 * std::max(1e-3, std::abs(fd)))
            << "sample " << j << " output " << k;
        ++checked;
      }
    }
    EXPECT_GT(checked, 200);
  }
}

// The loss's gradient carried through the policy network's backward pass equals finite
// differences of the loss in the network's parameters.
TEST(PpoPolicyLoss, GradientThroughTheNetwork) {
  Rng rng(12);
  const int obs = 7, a_dim = 2, n = 32;
  nn::Mlp<double> policy({obs, 16, 16, 2 * a_dim});
  policy.init_normc(rng, 1.0, 0.3);
  const M x = M::Random(obs, n);
  nn::Mlp<double>::Workspace ws;
  PolicyBatch b = make_batch(rng, a_dim, n);
  b.old_out = policy.forward(x, ws);
  b.logp_behaviour = gaussian_log_prob<double>(b.old_out, b.actions);
  // Move the policy a little so that ratios differ from 1.
  for (double& p : policy.params()) p += rng.uniform(-0.05, 0.05);
  auto loss_at = [&]() {
    M d;
    return ppo_policy_loss<double>(policy.forward(x, ws), b.old_out, b.actions, b.logp_behaviour,
                                   b.adv, 0.3, 0.5, d)
        .loss;
  };
  M d_out;
  ppo_policy_loss<double>(policy.forward(x, ws), b.old_out, b.actions, b.logp_behaviour, b.adv, 0.3,
                          0.5, d_out);
  policy.zero_grad();
  policy.backward(d_out, ws);
  const std::vector<double> grad(policy.grads().begin(), policy.grads().end());
  const double h = 1e-6;
  for (size_t i = 0; i < policy.num_params(); i += 3) {
    const double saved = policy.params()[i];
    policy.params()[i] = saved + h;
    const double up = loss_at();
    policy.params()[i] = saved - h;
    const double down = loss_at();
    policy.params()[i] = saved;
    const double fd = (up - down) / (2 * h);
    ASSERT_NEAR(grad[i], fd, 1e-4 * std::max(1e-2, std::abs(fd))) << "param " << i;
  }
}

TEST(ClippedValueLoss, GradientAndBranches) {
  Rng rng(13);
  const int n = 200;
  V v(n), v_old(n), target(n);
  for (int j = 0; j < n; ++j) {
    v_old(j) = rng.uniform(-20, 20);
    v(j) = v_old(j) + rng.uniform(-15, 15);  // beyond vf_clip = 10 for some
    target(j) = rng.uniform(-30, 30);
  }
  V d, scratch;
  const double loss = clipped_value_loss<double>(v, v_old, target, 10.0, d);
  EXPECT_GT(loss, 0.0);
  const double h = 1e-6;
  for (int j = 0; j < n; ++j) {
    if (std::abs(std::abs(v(j) - v_old(j)) - 10.0) < 1e-3) continue;
    V up = v, down = v;
    up(j) += h;
    down(j) -= h;
    const double fd = (clipped_value_loss<double>(up, v_old, target, 10.0, scratch) -
                       clipped_value_loss<double>(down, v_old, target, 10.0, scratch)) /
                      (2 * h);
    ASSERT_NEAR(d(j), fd, 1e-4 * std::max(1e-3, std::abs(fd))) << "sample " << j;
  }
  // Inside the clip range and closer than the clipped estimate, the loss is plain MSE.
  V a(1), a_old(1), t(1), g;
  a << 1.0;
  a_old << 0.5;
  t << 1.5;
  EXPECT_NEAR(clipped_value_loss<double>(a, a_old, t, 10.0, g), 0.25, 1e-12);
  EXPECT_NEAR(g(0), -1.0, 1e-12);
}

}  // namespace
}  // namespace copo::learner
