#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>

#include "actor/experiment_config.h"
#include "common/config/config_error.h"
#include "learner/gae.h"
#include "learner/gemm_threads.h"
#include "learner/local_trainer.h"
#include "learner/progress_log.h"
#include "train_test_config.h"

namespace copo::learner {
namespace {

Vec<float> vec(std::initializer_list<float> v) {
  Vec<float> out(static_cast<int>(v.size()));
  int i = 0;
  for (float x : v) out(i++) = x;
  return out;
}

TEST(Standardize, ZeroMeanUnitStdAndRawMoments) {
  const Vec<float> x = vec({1, 2, 3, 4, 10});
  double m, sd;
  const Vec<float> z = standardize(x, &m, &sd);
  EXPECT_NEAR(m, 4.0, 1e-6);
  EXPECT_NEAR(sd, std::sqrt((9 + 4 + 1 + 0 + 36) / 5.0), 1e-6);
  EXPECT_NEAR(z.mean(), 0.0, 1e-6);
  EXPECT_NEAR(std::sqrt(z.array().square().mean()), 1.0, 1e-5);
  // A constant batch divides by the 1e-4 floor, not by zero.
  const Vec<float> c = standardize(vec({2, 2, 2}));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c(i), 0.0f);
}

TEST(AdaptiveKl, RaisesAndLowersAroundTheTarget) {
  EXPECT_DOUBLE_EQ(adapt_kl_coef(1.0, 0.03, 0.01), 1.5);
  EXPECT_DOUBLE_EQ(adapt_kl_coef(1.0, 0.004, 0.01), 0.5);
  EXPECT_DOUBLE_EQ(adapt_kl_coef(1.0, 0.01, 0.01), 1.0);
}

// GAE per segment: terminated segments bootstrap 0, cut ones the value of their bootstrap obs.
TEST(StreamTargets, SegmentsBootstrapCorrectly) {
  Batch b;
  b.obs.resize(1, 5);
  b.rewards[kIndividual] = vec({1, 0, 2, 0.5f, -1});
  b.segments = {{0, 2, true, -1}, {2, 3, false, 0}};
  const Vec<float> values = vec({0.5f, 1, -1, 0, 2});
  const Vec<float> boot = vec({3.0f});
  const StreamTargets t = compute_stream_targets(b, kIndividual, values, boot, 0.9, 0.8);
  std::vector<float> a1(2), t1(2), a2(3), t2(3);
  const std::vector<float> r1 = {1, 0}, v1 = {0.5f, 1}, r2 = {2, 0.5f, -1}, v2 = {-1, 0, 2};
  compute_gae<float>(r1, v1, 0.0f, 0.9, 0.8, a1, t1);
  compute_gae<float>(r2, v2, 3.0f, 0.9, 0.8, a2, t2);
  EXPECT_FLOAT_EQ(t.advantages(0), a1[0]);
  EXPECT_FLOAT_EQ(t.advantages(1), a1[1]);
  for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(t.advantages(2 + i), a2[i]);
  EXPECT_FLOAT_EQ(t.targets(4), a2[2] + 2.0f);
}

// The reparameterised LCF objective's gradient against central finite differences in (p, q).
TEST(LcfObjective, GradientMatchesFiniteDifferences) {
  Rng rng(3);
  const int n = 40;
  Vec<float> ai(n), an(n);
  for (int i = 0; i < n; ++i) {
    ai(i) = static_cast<float>(rng.normal());
    an(i) = static_cast<float>(rng.normal() + 0.5);
  }
  std::vector<int> index(n);
  std::vector<double> eps(n);
  for (int i = 0; i < n; ++i) {
    index[i] = i;
    eps[i] = rng.normal();
  }
  for (double p : {0.0, 0.4, -0.7}) {
    for (double q : {std::log(0.1), std::log(0.4)}) {
      LcfDistribution lcf{p, q};
      double dp, dq, obj;
      lcf_objective_gradient(lcf, ai, an, eps, index, 0.2, 1.3, &dp, &dq, &obj);
      auto objective = [&](double pp, double qq) {
        double a, b, o;
        lcf_objective_gradient(LcfDistribution{pp, qq}, ai, an, eps, index, 0.2, 1.3, &a, &b, &o);
        return o;
      };
      const double h = 1e-6;
      const double fd_p = (objective(p + h, q) - objective(p - h, q)) / (2 * h);
      const double fd_q = (objective(p, q + h) - objective(p, q - h)) / (2 * h);
      EXPECT_NEAR(dp, fd_p, 1e-6 + 1e-4 * std::abs(fd_p));
      EXPECT_NEAR(dq, fd_q, 1e-6 + 1e-4 * std::abs(fd_q));
    }
  }
}

// With A^N = A^I = A > 0, A_hat = (cos x + sin x) A: the objective is largest at x = 45 degrees,
// so the gradient pushes mu up from 0 and down from 60 degrees.
TEST(LcfObjective, EqualAdvantagesPushTowardsFortyFiveDegrees) {
  const int n = 10;
  Vec<float> a(n);
  a.setConstant(1.0f);
  std::vector<int> index(n);
  std::vector<double> eps(n, 0.0);
  for (int i = 0; i < n; ++i) index[i] = i;
  double dp, dq;
  lcf_objective_gradient(LcfDistribution{0.0, std::log(0.1)}, a, a, eps, index, 0.0, 1.0, &dp, &dq);
  EXPECT_GT(dp, 0.0);
  EXPECT_NEAR(dp, 0.5 * kPi,
              1e-6);  // d/dx (cos x + sin x) at 0 is 1, times pi/2, times 1 - tanh^2 0
  lcf_objective_gradient(LcfDistribution{std::atanh(60.0 / 90.0), std::log(0.1)}, a, a, eps, index,
                         0.0, 1.0, &dp, &dq);
  EXPECT_LT(dp, 0.0);
}

// A 6-agent Intersection CoPO run small enough for unit tests.
TrainConfig small_copo_config() {
  TrainConfig c = test::small_train_config("intersection", 6, 120, 32);
  c.algorithm = Algorithm::kCopo;
  c.minibatch = 64;
  c.sgd_epochs = 2;
  return c;
}

// A short CoPO run on a small Intersection: batches are well formed, every transition is in
// exactly one segment, the LCF feature is the last observation value, and the update runs.
// The distributed learner trains on batches from elsewhere: its trainer builds no scene (the
// network sizes come from the config), for every algorithm, through updates and checkpoints.
TEST(CopoTrainer, BuildsNoScene) {
  for (Algorithm a :
       {Algorithm::kCopo, Algorithm::kIpo, Algorithm::kMfpo, Algorithm::kCcppo, Algorithm::kCl}) {
    TrainConfig c = small_copo_config();
    c.algorithm = a;
    Sampler sampler(c);  // the actors' side
    Batch b;
    sampler.collect_batch(CopoTrainer(c).policy(), LcfDistribution{}, b);
    const long before = sim::Scene::constructed();
    CopoTrainer t(c);
    EXPECT_EQ(t.inputs().obs_dim, sampler.obs_dim()) << algorithm_name(a);
    EXPECT_EQ(t.inputs().critic_dim, sampler.critic_dim()) << algorithm_name(a);
    t.train_on(b);
    CopoTrainer u(c);
    u.restore(t.checkpoint());
    EXPECT_EQ(sim::Scene::constructed(), before) << algorithm_name(a);
    EXPECT_FALSE(t.checkpoint().has_sampler_rng());
  }
}

TEST(CopoTrainer, BatchesAreWellFormedAndTheUpdateRuns) {
  TrainConfig c = small_copo_config();
  c.lcf_init_degrees = 20.0;
  LocalTrainer trainer(c);
  for (int it = 0; it < 3; ++it) {
    const IterationStats s = trainer.train_iteration();
    Batch b;
    trainer.collector().collect(trainer.policy(), trainer.lcf(), b);
    EXPECT_EQ(b.env_steps, 120);
    EXPECT_EQ(b.obs.rows(), 92);
    std::vector<int> covered(b.size(), 0);
    int cut = 0;
    for (const Segment& seg : b.segments) {
      ASSERT_GT(seg.length, 0);
      for (int i = seg.start; i < seg.start + seg.length; ++i) ++covered[i];
      if (!seg.terminated) {
        ASSERT_GE(seg.bootstrap, 0);
        ASSERT_LT(seg.bootstrap, b.bootstrap_obs.cols());
        ++cut;
      }
    }
    for (int k : covered) ASSERT_EQ(k, 1);
    EXPECT_EQ(cut, b.bootstrap_obs.cols());
    for (int i = 0; i < b.size(); ++i) {
      ASSERT_FLOAT_EQ(b.obs(91, i), LcfDistribution::feature(b.lcf(i)));
      ASSERT_TRUE(std::isfinite(b.logp(i)));
    }
    EXPECT_TRUE(std::isfinite(s.policy_loss));
    EXPECT_TRUE(std::isfinite(s.lcf_mean_deg));
    EXPECT_GT(s.batch_agent_steps, 0);
  }
  EXPECT_EQ(trainer.env_steps(), 360);
}

// A batch of `n` transitions of one agent, all alike when `identical` (then every minibatch's
// g1 . g2 is the whole batch's), random otherwise.
Batch lcf_test_batch(int obs_dim, int n, bool identical) {
  Rng rng(11);
  Batch b;
  b.obs_dim = obs_dim;
  b.obs.resize(obs_dim, n);
  b.actions.resize(2, n);
  b.logp.resize(n);
  for (int s = 0; s < 3; ++s) b.rewards[s].resize(n);
  b.lcf.resize(n);
  for (int j = 0; j < n; ++j) {
    Rng fresh(5);  // the same draws for every sample
    Rng& r = identical ? fresh : rng;
    for (int i = 0; i < obs_dim; ++i) b.obs(i, j) = static_cast<float>(0.5 + 0.3 * r.normal());
    b.actions(0, j) = static_cast<float>(r.normal());
    b.actions(1, j) = static_cast<float>(r.normal());
    b.logp(j) = static_cast<float>(-2.0 + 0.1 * r.normal());
    for (int s = 0; s < 3; ++s) b.rewards[s](j) = static_cast<float>(r.normal());
    b.lcf(j) = static_cast<float>(0.1 * r.normal());
  }
  // One segment per sample: alike samples get alike advantages.
  for (int j = 0; j < n; ++j) b.segments.push_back({j, 1, true, -1});
  b.env_steps = n;
  return b;
}

// per_minibatch computes g1, g2 and s on each LCF minibatch. With one minibatch holding the
// whole batch it is product_of_means (to float rounding); on a batch of alike samples every
// minibatch's s is the batch's, so both steps agree to float rounding; on a batch whose samples
// differ they part.
TEST(LcfMetaGradient, PerMinibatchScaleIsTheMinibatchesOwn) {
  auto lcf_after = [](const std::string& rule, int minibatch, const Batch& b, double* s) {
    TrainConfig c = small_copo_config();
    c.matmul = "eigen";
    c.lcf_gradient = rule;
    c.minibatch = minibatch;
    c.lcf_epochs = 2;
    c.lcf_lr = 1e-2;
    LocalTrainer t(c);
    *s = t.update(b).lcf_s;
    return std::pair{t.lcf().p, t.lcf().q};
  };
  TrainConfig probe = small_copo_config();
  const int obs_dim = LocalTrainer(probe).collector().obs_dim();
  double s1, s2;
  const Batch random = lcf_test_batch(obs_dim, 96, false);
  // (The minibatch holds the batch in shuffled order: the same sums, in another order.)
  const auto whole = lcf_after("per_minibatch", 96, random, &s1),
             once = lcf_after("product_of_means", 96, random, &s2);
  EXPECT_NEAR(s1, s2, 1e-5 * std::abs(s2));
  EXPECT_NEAR(whole.first, once.first, 1e-7);
  EXPECT_NEAR(whole.second, once.second, 1e-7);
  const Batch alike = lcf_test_batch(obs_dim, 96, true);
  const auto a = lcf_after("per_minibatch", 32, alike, &s1),
             b = lcf_after("product_of_means", 32, alike, &s2);
  EXPECT_NEAR(s1, s2, 1e-5 * std::abs(s2) + 1e-9);
  EXPECT_NEAR(a.first, b.first, 1e-6);
  EXPECT_NEAR(a.second, b.second, 1e-6);
  const auto c = lcf_after("per_minibatch", 32, random, &s1),
             d = lcf_after("product_of_means", 32, random, &s2);
  EXPECT_GT(std::abs(s1 - s2), 1e-3 * std::abs(s2));
  EXPECT_GT(std::abs(c.first - d.first), 1e-6);
}

}  // namespace
}  // namespace copo::learner

#include "learner/lcf_update.h"

namespace copo::learner {
namespace {

// J_G: the mean clipped surrogate (clip 0.3) of the global advantage at policy p.
double clipped_surrogate(const nn::Mlp<double>& p, const Mat<double>& obs,
                         const Mat<double>& actions, const Vec<double>& logp_b,
                         const Vec<double>& adv_g) {
  Mat<double> unused;
  typename nn::Mlp<double>::Workspace w;
  const Mat<double> out = p.forward(obs, w);
  return -ppo_policy_loss<double>(out, out, actions, logp_b, adv_g, 0.3, 0.0, unused).loss;
}

// The first-order LCF meta-gradient on a tiny problem where it is exact: every sample has the
// same observation and action, so grad log pi is one vector g for all of them. Then the
// finite-difference derivative of J_G(theta_old + alpha grad_theta mean[log pi A_hat(p, q)])
// must equal alpha * s * d mean(A_hat) / d(p, q), in sign and in size.
TEST(LcfMetaGradient, MatchesFiniteDifferenceOfTheFirstOrderObjective) {
  Rng rng(21);
  const int obs_dim = 3, n = 16;
  nn::Mlp<double> old_policy({obs_dim, 8, 4});
  old_policy.init_normc(rng, 1.0, 0.3);
  Mat<double> obs(obs_dim, n), actions(2, n);
  const Vec<double> o = Vec<double>::Random(obs_dim);
  const Vec<double> a = Vec<double>::Random(2);
  for (int j = 0; j < n; ++j) {
    obs.col(j) = o;
    actions.col(j) = a;
  }
  typename nn::Mlp<double>::Workspace ws;
  const Vec<double> logp_b = gaussian_log_prob<double>(old_policy.forward(obs, ws), actions);
  Vec<float> adv_i(n), adv_n(n);
  Vec<double> adv_g(n);
  for (int j = 0; j < n; ++j) {
    adv_i(j) = static_cast<float>(rng.normal());
    adv_n(j) = static_cast<float>(rng.normal() + 1.0);
    adv_g(j) = rng.normal();
  }
  std::vector<int> index(n);
  std::vector<double> eps(n);
  for (int j = 0; j < n; ++j) {
    index[j] = j;
    eps[j] = rng.normal();
  }
  const double m = 0.3, s_d = 1.7, alpha = 1e-3;
  const std::vector<double> g = mean_log_prob_gradient<double>(old_policy, obs, actions);
  auto policy_after = [&](const LcfDistribution& lcf) {
    double unused_p, unused_q, mean_hat;
    lcf_objective_gradient(lcf, adv_i, adv_n, eps, index, m, s_d, &unused_p, &unused_q, &mean_hat);
    // grad_theta mean[log pi A_hat] = g * mean(A_hat) when every sample's grad log pi is g.
    nn::Mlp<double> p = old_policy;
    for (size_t i = 0; i < p.num_params(); ++i) p.params()[i] += alpha * g[i] * mean_hat;
    return p;
  };
  auto global_objective = [&](const nn::Mlp<double>& p) {
    return clipped_surrogate(p, obs, actions, logp_b, adv_g);
  };
  for (double p0 : {0.0, 0.5}) {
    const LcfDistribution lcf{p0, std::log(0.2)};
    const nn::Mlp<double> new_policy = policy_after(lcf);
    const double s =
        lcf_meta_scale<double>(old_policy, new_policy, obs, actions, logp_b, adv_g, 0.3);
    double d_p, d_q;
    lcf_objective_gradient(lcf, adv_i, adv_n, eps, index, m, s_d, &d_p, &d_q);
    const double h = 1e-4;
    const double fd_p = (global_objective(policy_after({p0 + h, lcf.q})) -
                         global_objective(policy_after({p0 - h, lcf.q}))) /
                        (2 * h);
    const double fd_q = (global_objective(policy_after({p0, lcf.q + h})) -
                         global_objective(policy_after({p0, lcf.q - h}))) /
                        (2 * h);
    EXPECT_NE(s, 0.0);
    EXPECT_NEAR(alpha * s * d_p, fd_p, 1e-3 * std::abs(fd_p) + 1e-12) << "p0 = " << p0;
    EXPECT_NEAR(alpha * s * d_q, fd_q, 1e-3 * std::abs(fd_q) + 1e-12) << "p0 = " << p0;
    EXPECT_EQ(alpha * s * d_p > 0, fd_p > 0);
  }
}

// The per-sample meta-gradient on a problem where samples differ (observations and actions drawn
// at random): the finite-difference derivative of J_G(theta_old + alpha grad_theta
// mean[A_hat_j(mu, sigma) log pi_old(a_j | o_j)]) in mu and sigma must equal alpha times
// per_sample_lcf_gradient (the chain rule, exact).
TEST(LcfMetaGradient, PerSampleMatchesFiniteDifferenceWhereSamplesDiffer) {
  Rng rng(5);
  const int obs_dim = 3, n = 24;
  nn::Mlp<double> old_policy({obs_dim, 8, 4});
  old_policy.init_normc(rng, 1.0, 0.3);
  Mat<double> obs(obs_dim, n), actions(2, n);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < obs_dim; ++k) obs(k, j) = rng.uniform(-1.0, 1.0);
    for (int k = 0; k < 2; ++k) actions(k, j) = rng.uniform(-1.0, 1.0);
  }
  typename nn::Mlp<double>::Workspace ws;
  const Vec<double> logp_b = gaussian_log_prob<double>(old_policy.forward(obs, ws), actions);
  Vec<double> adv_i(n), adv_n(n), adv_g(n), eps(n);
  for (int j = 0; j < n; ++j) {
    adv_i(j) = rng.normal();
    adv_n(j) = rng.normal() + 0.5;
    adv_g(j) = rng.normal();
    eps(j) = rng.normal();
  }
  const double m = 0.3, s_d = 1.7, alpha = 1e-2, half_pi = 0.5 * kPi;
  auto a_hat = [&](double mu, double sigma) {
    Vec<double> a(n);
    for (int j = 0; j < n; ++j) {
      const double x = (mu + sigma * eps(j)) * half_pi;
      a(j) = (std::cos(x) * adv_i(j) + std::sin(x) * adv_n(j) - m) / s_d;
    }
    return a;
  };
  auto policy_after = [&](double mu, double sigma) {
    const std::vector<double> step =
        weighted_log_prob_gradient<double>(old_policy, obs, actions, a_hat(mu, sigma));
    nn::Mlp<double> p = old_policy;
    for (size_t i = 0; i < p.num_params(); ++i) p.params()[i] += alpha * step[i];
    return p;
  };
  auto global_objective = [&](const nn::Mlp<double>& p) {
    return clipped_surrogate(p, obs, actions, logp_b, adv_g);
  };
  for (double mu : {0.0, 0.4}) {
    const double sigma = 0.2, h = 1e-5;
    Vec<double> d_mu(n), d_sigma(n);
    for (int j = 0; j < n; ++j) {
      const double x = (mu + sigma * eps(j)) * half_pi;
      d_mu(j) = (-std::sin(x) * adv_i(j) + std::cos(x) * adv_n(j)) / s_d * half_pi;
      d_sigma(j) = d_mu(j) * eps(j);
    }
    const nn::Mlp<double> new_policy = policy_after(mu, sigma);
    const std::vector<double> g1 =
        surrogate_gradient<double>(new_policy, obs, actions, logp_b, adv_g, 0.3);
    const auto [g_mu, g_sigma] =
        per_sample_lcf_gradient<double>(g1, old_policy, obs, actions, d_mu, d_sigma);
    const double fd_mu = (global_objective(policy_after(mu + h, sigma)) -
                          global_objective(policy_after(mu - h, sigma))) /
                         (2 * h);
    const double fd_sigma = (global_objective(policy_after(mu, sigma + h)) -
                             global_objective(policy_after(mu, sigma - h))) /
                            (2 * h);
    ASSERT_GT(std::abs(fd_mu), 1e-6);
    EXPECT_NEAR(alpha * g_mu, fd_mu, 1e-4 * std::abs(fd_mu)) << "mu = " << mu;
    EXPECT_NEAR(alpha * g_sigma, fd_sigma, 1e-4 * std::abs(fd_sigma) + 1e-12) << "mu = " << mu;
  }
}

// The per-sample option trains: the LCF moves, stays finite, and lcf_s reports its estimate.
TEST(CopoTrainer, PerSampleLcfGradientUpdatesTheLcf) {
  TrainConfig c = small_copo_config();
  c.lcf_gradient = "per_sample";
  LocalTrainer trainer(c);
  const double p0 = trainer.lcf().p, q0 = trainer.lcf().q;
  for (int it = 0; it < 3; ++it) {
    const IterationStats s = trainer.train_iteration();
    EXPECT_TRUE(std::isfinite(s.lcf_s));
    EXPECT_TRUE(std::isfinite(s.lcf_mean_deg) && std::isfinite(s.lcf_std_deg));
  }
  EXPECT_NE(trainer.lcf().p, p0);
  EXPECT_NE(trainer.lcf().q, q0);
}

// Runs with the same seed and the same GEMM thread count are bit-identical, with several
// threads too (minibatches of 512 make the weight-gradient GEMMs deep enough to be blocked).
TEST(CopoTrainer, SameSeedAndThreadCountGiveBitIdenticalPolicies) {
  TrainConfig c = small_copo_config();
  c.env_steps_per_batch = 150;
  c.num_envs = 1;  // one scene, the batch's steps consecutive
  c.fragment_length = 0;
  c.hidden = 64;
  c.minibatch = 512;
  const int threads = Eigen::nbThreads();
  auto digest_after_two_iterations = [&](int gemm_threads) {
    use_gemm_threads(gemm_threads);
    LocalTrainer trainer(c);
    trainer.train_iteration();
    trainer.train_iteration();
    return parameter_digest(trainer.policy());
  };
  const uint64_t one = digest_after_two_iterations(1), two = digest_after_two_iterations(2);
  EXPECT_EQ(digest_after_two_iterations(1), one);
  EXPECT_EQ(digest_after_two_iterations(2), two);
  use_gemm_threads(threads);
}

// The task-parallel update (update_threads 2: the value nets beside the policy, the LCF step's
// two gradients side by side) computes the serial update's products, the value nets grouped
// differently: every network and the LCF equal the serial ones to float rounding after two
// updates on the same batches, for CoPO (value nets 1 and 2 on the worker) and IPO (its one value
// net there). And it is bit-identical to itself.
TEST(CopoTrainer, TwoUpdateThreadsMatchOneToFloatRounding) {
  for (Algorithm a : {Algorithm::kCopo, Algorithm::kIpo}) {
    TrainConfig c = small_copo_config();
    c.algorithm = a;
    c.precision = "fp32";  // bf16 rounding would hide a wrong sum behind its own
    // One thread per product, as the learner runs them: both threads then run products of the
    // same shapes (a primitive shared between them gave results that changed from run to run).
    const int threads = Eigen::nbThreads();
    use_gemm_threads(1);
    Sampler sampler(c);
    Batch b1, b2;
    sampler.collect_batch(CopoTrainer(c).policy(), LcfDistribution{}, b1);
    sampler.collect_batch(CopoTrainer(c).policy(), LcfDistribution{}, b2);
    auto train = [&](int update_threads) {
      TrainConfig t = c;
      t.update_threads = update_threads;
      auto trainer = std::make_unique<CopoTrainer>(t);
      trainer->update(b1);
      trainer->update(b2);
      return trainer;
    };
    const auto serial = train(1), parallel = train(2), again = train(2);
    auto max_diff = [](const nn::Mlp<float>& x, const nn::Mlp<float>& y) {
      float d = 0;
      for (size_t i = 0; i < x.params().size(); ++i)
        d = std::max(d, std::abs(x.params()[i] - y.params()[i]));
      return d;
    };
    EXPECT_LT(max_diff(serial->policy(), parallel->policy()), 1e-5f) << algorithm_name(a);
    for (int s = 0; s < (a == Algorithm::kCopo ? 3 : 1); ++s)
      EXPECT_LT(max_diff(serial->value(s), parallel->value(s)), 1e-5f) << algorithm_name(a) << s;
    EXPECT_NEAR(serial->lcf().p, parallel->lcf().p, 1e-6) << algorithm_name(a);
    EXPECT_NEAR(serial->lcf().q, parallel->lcf().q, 1e-6) << algorithm_name(a);
    // The parallel update moved the networks (the comparison is not of two untouched nets).
    EXPECT_GT(max_diff(parallel->policy(), CopoTrainer(c).policy()), 1e-4f);
    EXPECT_EQ(parameter_digest(parallel->policy()), parameter_digest(again->policy()));
    for (int s = 0; s < 3; ++s)
      EXPECT_EQ(parameter_digest(parallel->value(s)), parameter_digest(again->value(s)));
    EXPECT_EQ(parallel->lcf().p, again->lcf().p);
    EXPECT_EQ(parallel->lcf().q, again->lcf().q);
    use_gemm_threads(threads);
  }
}

// A checkpoint saved before update_threads existed resumes with the serial update.
TEST(CopoTrainer, OlderConfigsKeepTheSerialUpdate) {
  proto::Experiment e = to_proto(small_copo_config());
  e.clear_update_threads();
  EXPECT_EQ(from_saved_proto(e).update_threads, 1);
  EXPECT_EQ(from_proto(e).update_threads, 2);
  e.set_update_threads(3);
  EXPECT_THROW(from_proto(e), ConfigError);
}
}  // namespace
}  // namespace copo::learner
