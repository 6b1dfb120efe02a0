#include "learner/copo_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <tuple>
#include <utility>

#include "actor/experiment_config.h"
#include "common/logging.h"
#include "common/nn/vector_kernels.h"
#include "learner/checkpoint.h"
#include "learner/gae.h"
#include "learner/lcf_update.h"
#include "learner/ppo_losses.h"

namespace copo::learner {
namespace {

using Clock = std::chrono::steady_clock;

// Columns `idx[begin..end)` of m.
template <typename M>
M gather_cols(const M& m, const std::vector<int>& idx, size_t begin, size_t end) {
  M out(m.rows(), static_cast<int>(end - begin));
  for (size_t k = begin; k < end; ++k) out.col(static_cast<int>(k - begin)) = m.col(idx[k]);
  return out;
}

Vec<float> gather(const Vec<float>& v, const std::vector<int>& idx, size_t begin, size_t end) {
  Vec<float> out(static_cast<int>(end - begin));
  for (size_t k = begin; k < end; ++k) out(static_cast<int>(k - begin)) = v(idx[k]);
  return out;
}

void shuffle(std::vector<int>& idx, Rng& rng) {
  for (size_t i = idx.size(); i > 1; --i) std::swap(idx[i - 1], idx[rng.uniform_int(i)]);
}

}  // namespace

// Joins a running worker task on the way out of a scope that throws, so that the task never
// outlives the locals it reads.
struct JoinOnThrow {
  TaskWorker* worker;
  bool armed = true;
  ~JoinOnThrow() {
    if (!armed || !worker) return;
    try {
      worker->wait();
    } catch (...) {  // the first error is the one propagating
    }
  }
  void join() {
    armed = false;
    if (worker) worker->wait();
  }
};

StreamTargets compute_stream_targets(const Batch& batch, int stream, const Vec<float>& values,
                                     const Vec<float>& bootstrap_values, double gamma,
                                     double lambda) {
  StreamTargets t;
  t.values = values;
  t.advantages.resize(batch.size());
  t.targets.resize(batch.size());
  const Vec<float>& r = batch.rewards[stream];
  for (const Segment& s : batch.segments) {
    const float boot = s.terminated ? 0.0f : bootstrap_values(s.bootstrap);
    compute_gae<float>(std::span<const float>(r.data() + s.start, s.length),
                       std::span<const float>(values.data() + s.start, s.length), boot, gamma,
                       lambda, std::span<float>(t.advantages.data() + s.start, s.length),
                       std::span<float>(t.targets.data() + s.start, s.length));
  }
  return t;
}

Vec<float> standardize(const Vec<float>& x, double* mean_out, double* std_out) {
  const double n = std::max<double>(1.0, static_cast<double>(x.size()));
  double mean = 0.0;
  for (int i = 0; i < x.size(); ++i) mean += x(i);
  mean /= n;
  double var = 0.0;
  for (int i = 0; i < x.size(); ++i) var += (x(i) - mean) * (x(i) - mean);
  const double sd = std::sqrt(var / n);
  if (mean_out) *mean_out = mean;
  if (std_out) *std_out = sd;
  const double denom = std::max(1e-4, sd);
  Vec<float> out(x.size());
  for (int i = 0; i < x.size(); ++i) out(i) = static_cast<float>((x(i) - mean) / denom);
  return out;
}

void lcf_objective_gradient(const LcfDistribution& lcf, const Vec<float>& adv_i,
                            const Vec<float>& adv_n, const std::vector<double>& eps,
                            const std::vector<int>& index, double m, double s_d, double* d_p,
                            double* d_q, double* objective) {
  const double mu = lcf.mean(), sigma = lcf.stddev(), half_pi = 0.5 * kPi;
  const double denom = std::max(1e-4, s_d);
  double d_mu = 0.0, d_sigma = 0.0, obj = 0.0;
  for (size_t k = 0; k < index.size(); ++k) {
    const int i = index[k];
    const double x = (mu + sigma * eps[k]) * half_pi;
    const double ai = adv_i(i), an = adv_n(i);
    obj += (std::cos(x) * ai + std::sin(x) * an - m) / denom;
    const double d_x = (-std::sin(x) * ai + std::cos(x) * an) / denom;
    d_mu += d_x * half_pi;
    d_sigma += d_x * eps[k] * half_pi;
  }
  const double n = std::max<double>(1.0, static_cast<double>(index.size()));
  *d_p = d_mu / n * lcf.dmean_dp();
  *d_q = d_sigma / n * lcf.dstd_dq();
  if (objective) *objective = obj / n;
}

CopoTrainer::CopoTrainer(const TrainConfig& config)
    : config_(config),
      inputs_(network_inputs(config)),
      policy_({inputs_.obs_dim, config.hidden, config.hidden, 4}),
      old_policy_(policy_.sizes()),
      lcf_adam_(2, {config.lcf_lr, 0.9, 0.999, 1e-8}),
      kl_coef_(config.kl_coef),
      rng_(config.seed ^ 0x7EA1ULL) {
  validate(config_);
  Rng init(config.seed);
  policy_.init_normc(init, 1.0, 0.01);
  for (int s = 0; s < 3; ++s) {
    values_.emplace_back(std::vector<int>{inputs_.critic_dim, config.hidden, config.hidden, 1});
    values_.back().init_normc(init, 1.0, 0.01);
  }
  adams_.emplace_back(policy_.num_params(), nn::Adam<float>::Options{config.lr});
  for (int s = 0; s < 3; ++s)
    adams_.emplace_back(values_[s].num_params(), nn::Adam<float>::Options{config.lr});
  lcf_.p = std::atanh(config.lcf_init_degrees / 90.0);
  lcf_.q = std::log(config.lcf_init_std);
  old_policy_ = policy_;
  // values_ is complete: the backend keeps pointers to its elements.
  backend_ = make_network_backend(config_, &policy_, &old_policy_, &values_);
  if (config_.update_threads >= 2 && backend_->concurrent())
    worker_ = std::make_unique<TaskWorker>();
}

void CopoTrainer::predict_values(const Batch& b, Vec<float> out[3], Vec<float> boot[3]) {
  // MFPO / CCPPO critics see their own inputs; the others the observations.
  const bool own = b.critic_obs.size() == 0;
  const Mat<float>& in = own ? b.obs : b.critic_obs;
  const Mat<float>& boot_in = own ? b.bootstrap_obs : b.bootstrap_critic_obs;
  backend_->values_forward(in, 3, out);
  if (boot_in.cols() > 0)
    backend_->values_forward(boot_in, 3, boot);
  else
    for (int s = 0; s < 3; ++s) boot[s].resize(0);
}

IterationStats CopoTrainer::train_on(const Batch& b) {
  const auto t0 = Clock::now();
  IterationStats st = update(b);
  env_steps_ += b.env_steps;
  agent_steps_ += b.size();
  ++iteration_;
  st.iteration = iteration_;
  st.env_steps = env_steps_;
  st.agent_steps = agent_steps_;
  st.batch_agent_steps = b.size();
  st.metrics = b.metrics;
  st.update_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return st;
}

namespace {

// Median and 99th percentile of |exp(logp - base) - 1|.
std::pair<double, double> ratio_deviation(const Vec<float>& logp, const Vec<float>& base) {
  std::vector<double> d(static_cast<size_t>(logp.size()));
  for (int j = 0; j < logp.size(); ++j)
    d[j] = std::abs(std::exp(double(logp(j)) - double(base(j))) - 1.0);
  if (d.empty()) return {0.0, 0.0};
  auto at = [&](double q) {
    const size_t k = std::min(d.size() - 1, static_cast<size_t>(q * double(d.size() - 1) + 0.5));
    std::nth_element(d.begin(), d.begin() + k, d.end());
    return d[k];
  };
  const double p50 = at(0.5), p99 = at(0.99);
  return {p50, p99};
}

}  // namespace

IterationStats CopoTrainer::update(const Batch& b) {
  IterationStats st;
  const int n = b.size();
  if (n == 0) return st;
  const bool copo = config_.uses_lcf();
  // Every update starts from the networks as they are now (steps, restores, copies).
  old_policy_ = policy_;
  backend_->load(PolicyNet::kCurrent);
  backend_->load(PolicyNet::kOld);
  backend_->load_values();
  const Mat<float> old_out = backend_->forward(PolicyNet::kCurrent, b.obs);

  // The ratio's base. fp32: the actors' behaviour log-probabilities (their fp32 forward equals
  // ours to float rounding). bf16: the learner's own log-probabilities of the same policy
  // (decoupled PPO's proximal policy), so that the ratio starts at 1 instead of at the bf16
  // rounding of the outputs; each sample's term is then weighted by pi_proximal / pi_behaviour,
  // which keeps the off-policy correction of asynchronous sampling.
  Vec<float> logp_base = b.logp, weight_values;
  const Vec<float>* weights = nullptr;
  if (backend_->bf16()) {
    logp_base = gaussian_log_prob<float>(old_out, b.actions);
    // Truncated at kMaxProximalWeight: a sample far off the learner's policy (an actor a few
    // versions behind, or ahead of a learner resumed from an older checkpoint) counts at most
    // that many times instead of overflowing the update (measured in sync mode: 1 +- 0.09).
    weight_values =
        (logp_base - b.logp).array().min(static_cast<float>(std::log(kMaxProximalWeight))).exp();
    weights = &weight_values;
  }

  Vec<float> v[3], vb[3];
  predict_values(b, v, vb);
  const double gammas[3] = {config_.gamma_individual, config_.gamma_neighbourhood,
                            config_.gamma_global};
  StreamTargets t[3];
  for (int s = 0; s < 3; ++s)
    t[s] = compute_stream_targets(b, s, v[s], vb[s], gammas[s], config_.lambda);

  // The policy's advantage: A^I for IPO; the coordinated A^C = cos(phi) A^I + sin(phi) A^N for
  // CoPO, standardised over the batch (its raw mean and std feed the LCF step).
  double m = 0.0, s_d = 1.0;
  Vec<float> adv;
  if (copo) {
    Vec<float> coordinated(n);
    for (int i = 0; i < n; ++i) {
      const double phi = LcfDistribution::angle(b.lcf(i));
      coordinated(i) = static_cast<float>(std::cos(phi) * t[kIndividual].advantages(i) +
                                          std::sin(phi) * t[kNeighbourhood].advantages(i));
    }
    adv = standardize(coordinated, &m, &s_d);
  } else {
    adv = standardize(t[kIndividual].advantages);
  }

  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  const int streams = copo ? 3 : 1;
  // With a worker, each minibatch's value nets [split, streams) train on it while this thread
  // trains the policy and nets [0, split): CoPO's value nets 1 and 2 there, the policy and net 0
  // here (about equal work); one value net there otherwise. Their losses and optimisers are
  // independent within a minibatch, so this is one join per minibatch.
  const int split = !worker_ ? streams : streams > 1 ? 1 : 0;
  if (worker_) {
    if (split > 0) backend_->load_values(0, split);
    backend_->load_values(split, streams - split);
  }
  long worker_skips = 0;
  double kl_sum = 0.0, clip_sum = 0.0, ploss_sum = 0.0, vloss_sum[3] = {0, 0, 0};
  int minibatches = 0;
  bool first_minibatch = true;
  for (int epoch = 0; epoch < config_.sgd_epochs; ++epoch) {
    shuffle(idx, rng_);
    const bool last_epoch = epoch + 1 == config_.sgd_epochs;
    for (size_t begin = 0; begin < idx.size(); begin += config_.minibatch) {
      const size_t end = std::min(idx.size(), begin + static_cast<size_t>(config_.minibatch));
      const Mat<float> obs = gather_cols(b.obs, idx, begin, end);
      const Mat<float> critic_in =
          b.critic_obs.size() == 0 ? obs : gather_cols(b.critic_obs, idx, begin, end);
      const Mat<float> act = gather_cols(b.actions, idx, begin, end);
      const Mat<float> old = gather_cols(old_out, idx, begin, end);
      const Vec<float> logp_b = gather(logp_base, idx, begin, end),
                       a = gather(adv, idx, begin, end);
      const Vec<float> w = weights ? gather(*weights, idx, begin, end) : Vec<float>();
      // Value nets [first, first + count): loss, gradient, Adam step (vloss_sum[s] and each net's
      // optimiser belong to one thread).
      auto value_step = [&](int first, int count, long* skips) {
        if (count <= 0) return;
        const ValueGradient loss = [&](int s, const Vec<float>& pred, Vec<float>& d_v) {
          const double vl = clipped_value_loss<float>(pred, gather(t[s].values, idx, begin, end),
                                                      gather(t[s].targets, idx, begin, end),
                                                      config_.vf_clip, d_v);
          if (last_epoch) vloss_sum[s] += vl;
        };
        if (worker_)
          backend_->values_gradient(critic_in, first, count, loss);
        else
          backend_->values_gradient(critic_in, count, loss);
        for (int s = first; s < first + count; ++s) {
          if (nn::all_finite(values_[s].grads().data(), values_[s].grads().size()))
            adams_[1 + s].step(values_[s].params(), values_[s].grads());
          else
            ++*skips;
        }
        if (worker_)
          backend_->load_values(first, count);
        else
          backend_->load_values();
      };
      JoinOnThrow join{worker_.get()};
      if (worker_) worker_->run([&] { value_step(split, streams - split, &worker_skips); });
      PolicyLossStats ps;
      backend_->gradient(PolicyNet::kCurrent, obs, [&](const Mat<float>& out, int, Mat<float>& d) {
        if (first_minibatch) {
          const Vec<float> logp = gaussian_log_prob<float>(out, act);
          std::tie(st.ratio_dev_p50, st.ratio_dev_p99) = ratio_deviation(logp, logp_b);
          st.behaviour_ratio_dev_p99 =
              ratio_deviation(logp, gather(b.logp, idx, begin, end)).second;
        }
        ps = ppo_policy_loss<float>(out, old, act, logp_b, a, config_.clip, kl_coef_, d,
                                    weights ? &w : nullptr);
      });
      first_minibatch = false;
      // A non-finite gradient (an overflow on a hostile or degenerate batch) skips the step
      // instead of turning the weights into NaN for good.
      if (nn::all_finite(policy_.grads().data(), policy_.grads().size())) {
        adams_[0].step(policy_.params(), policy_.grads());
        backend_->load(PolicyNet::kCurrent);
      } else {
        ++st.skipped_steps;
      }
      value_step(0, split, &st.skipped_steps);
      join.join();
      st.skipped_steps += std::exchange(worker_skips, 0);
      if (last_epoch) {
        kl_sum += ps.mean_kl;
        clip_sum += ps.clip_fraction;
        ploss_sum += ps.loss;
        ++minibatches;
      }
    }
  }
  if (st.skipped_steps > 0)
    spdlog::warn("update {}: {} optimiser steps skipped (non-finite gradients)", iteration_ + 1,
                 st.skipped_steps);
  st.mean_kl = kl_sum / std::max(1, minibatches);
  st.clip_fraction = clip_sum / std::max(1, minibatches);
  st.policy_loss = ploss_sum / std::max(1, minibatches);
  for (int s = 0; s < 3; ++s) st.value_loss[s] = vloss_sum[s] / std::max(1, minibatches);
  // Adaptive KL coefficient.
  kl_coef_ = adapt_kl_coef(kl_coef_, st.mean_kl, config_.kl_target);
  st.kl_coef = kl_coef_;

  if (config_.algorithm == Algorithm::kCopo && config_.lcf_epochs > 0) {
    const Vec<float> adv_g = standardize(t[kGlobal].advantages);
    st.lcf_s = update_lcf(b, logp_base, weights, t[kIndividual].advantages,
                          t[kNeighbourhood].advantages, adv_g, m, s_d);
  }
  st.has_lcf = config_.uses_lcf();
  if (st.has_lcf) {
    st.lcf_mean_deg = lcf_.mean_degrees();
    st.lcf_std_deg = lcf_.stddev_degrees();
  }
  return st;
}

std::vector<float> CopoTrainer::surrogate_gradient(const Mat<float>& obs, std::span<const int> cols,
                                                   const Mat<float>& actions,
                                                   const Vec<float>& logp_base,
                                                   const Vec<float>* weights,
                                                   const Vec<float>& advantages) {
  const int n = cols.empty() ? static_cast<int>(obs.cols()) : static_cast<int>(cols.size());
  const OutputGradient loss = [&](const Mat<float>& out, int begin, Mat<float>& d) {
    const int len = static_cast<int>(out.cols());
    const Vec<float> w = weights ? Vec<float>(weights->segment(begin, len)) : Vec<float>();
    ppo_policy_loss<float>(out, out, actions.middleCols(begin, len), logp_base.segment(begin, len),
                           advantages.segment(begin, len), config_.clip, 0.0, d,
                           weights ? &w : nullptr);
    // The loss above is the mean over this chunk; the gradient is of the mean over all n.
    if (len != n) d *= static_cast<float>(len) / static_cast<float>(n);
  };
  if (cols.empty())
    backend_->gradient(PolicyNet::kCurrent, obs, loss);
  else
    backend_->retained_gradient(PolicyNet::kCurrent, cols.data(), n, loss);
  std::vector<float> g(policy_.grads().begin(), policy_.grads().end());
  for (float& x : g) x = -x;  // the loss is the negative surrogate
  return g;
}

std::vector<float> CopoTrainer::old_log_prob_gradient(const Mat<float>& obs,
                                                      std::span<const int> cols,
                                                      const Mat<float>& actions,
                                                      const Vec<float>* weights) {
  const int n = cols.empty() ? static_cast<int>(obs.cols()) : static_cast<int>(cols.size());
  const Vec<float> none;
  const OutputGradient loss = [&](const Mat<float>& out, int begin, Mat<float>& d) {
    log_prob_output_gradient<float>(out, actions, weights ? *weights : none, begin, n, d);
  };
  if (cols.empty())
    backend_->gradient(PolicyNet::kOld, obs, loss);
  else
    backend_->retained_gradient(PolicyNet::kOld, cols.data(), n, loss);
  return {old_policy_.grads().begin(), old_policy_.grads().end()};
}

double CopoTrainer::lcf_step_size(const Mat<float>& obs, std::span<const int> cols,
                                  const Mat<float>& actions, const Vec<float>& logp_base,
                                  const Vec<float>* weights, const Vec<float>& adv_g_std) {
  if (!worker_)
    return dot(surrogate_gradient(obs, cols, actions, logp_base, weights, adv_g_std),
               old_log_prob_gradient(obs, cols, actions, nullptr));
  // The two gradients are of different nets (the policy now, the policy at the update's start).
  std::vector<float> g2;
  JoinOnThrow join{worker_.get()};
  worker_->run([&] { g2 = old_log_prob_gradient(obs, cols, actions, nullptr); });
  const std::vector<float> g1 =
      surrogate_gradient(obs, cols, actions, logp_base, weights, adv_g_std);
  join.join();
  return dot(g1, g2);
}

double CopoTrainer::update_lcf(const Batch& b, const Vec<float>& logp_base,
                               const Vec<float>* weights, const Vec<float>& adv_i,
                               const Vec<float>& adv_n, const Vec<float>& adv_g_std, double m,
                               double s_d) {
  if (config_.per_sample_lcf_gradient())
    return update_lcf_per_sample(b, logp_base, weights, adv_i, adv_n, adv_g_std, s_d);
  const int n = b.size();
  // product_of_means: s = g1 . g2 over the whole batch (learner/lcf_update.h), once.
  // per_minibatch (the authors' code): g1, g2 and s from each LCF minibatch, the same samples as
  // its d mean(A_hat) / d(p, q); logged: the mean of the minibatches' s.
  const bool per_minibatch = config_.lcf_gradient == "per_minibatch";
  double s =
      per_minibatch ? 0.0 : lcf_step_size(b.obs, {}, b.actions, logp_base, weights, adv_g_std);
  if (per_minibatch) {
    // Neither policy net changes during the LCF epochs: the backend keeps what their gradients
    // over the batch's samples need once (oneDNN: every layer's activations, the two nets side
    // by side), so that each minibatch's g1 and g2 repeat no forward pass.
    JoinOnThrow join{worker_.get()};
    if (worker_) worker_->run([&] { backend_->retain(PolicyNet::kOld, b.obs); });
    backend_->retain(PolicyNet::kCurrent, b.obs);
    if (!worker_) backend_->retain(PolicyNet::kOld, b.obs);
    join.join();
  }
  double s_sum = 0.0;
  int minibatches = 0;
  // Ascend s * d mean(A_hat) / d(p, q) with Adam: minimise -s * mean(A_hat).
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::vector<double> eps;
  std::vector<int> mb;
  for (int epoch = 0; epoch < config_.lcf_epochs; ++epoch) {
    shuffle(idx, rng_);
    for (size_t begin = 0; begin < idx.size(); begin += config_.minibatch) {
      const size_t end = std::min(idx.size(), begin + static_cast<size_t>(config_.minibatch));
      mb.assign(idx.begin() + begin, idx.begin() + end);
      if (per_minibatch) {
        const Mat<float> act = gather_cols(b.actions, idx, begin, end);
        const Vec<float> w = weights ? gather(*weights, idx, begin, end) : Vec<float>();
        s = lcf_step_size(b.obs, mb, act, gather(logp_base, idx, begin, end),
                          weights ? &w : nullptr, gather(adv_g_std, idx, begin, end));
        s_sum += s;
        ++minibatches;
      }
      eps.resize(mb.size());
      for (double& e : eps) e = rng_.normal();
      double d_p, d_q;
      lcf_objective_gradient(lcf_, adv_i, adv_n, eps, mb, m, s_d, &d_p, &d_q);
      std::vector<double> params = {lcf_.p, lcf_.q}, grads = {-s * d_p, -s * d_q};
      if (!std::isfinite(grads[0]) || !std::isfinite(grads[1])) continue;  // see update()
      lcf_adam_.step(params, grads);
      lcf_.p = params[0];
      lcf_.q = params[1];
    }
  }
  return per_minibatch ? s_sum / std::max(1, minibatches) : s;
}

double CopoTrainer::update_lcf_per_sample(const Batch& b, const Vec<float>& logp_base,
                                          const Vec<float>* weights, const Vec<float>& adv_i,
                                          const Vec<float>& adv_n, const Vec<float>& adv_g_std,
                                          double s_d) {
  const int n = b.size();
  const std::vector<float> g1 =
      surrogate_gradient(b.obs, {}, b.actions, logp_base, weights, adv_g_std);
  // Each sample's dA_hat/dmu and dA_hat/dsigma at the LCF its agent actually drew, u = mu + sigma
  // eps (the policy was updated with that u's angle).
  const double mu = lcf_.mean(), sigma = lcf_.stddev(), half_pi = 0.5 * kPi;
  const double denom = std::max(1e-4, s_d);
  Vec<float> d_mu(n), d_sigma(n);
  for (int i = 0; i < n; ++i) {
    const double phi = LcfDistribution::angle(b.lcf(i));
    const double d_u = (-std::sin(phi) * adv_i(i) + std::cos(phi) * adv_n(i)) / denom * half_pi;
    d_mu(i) = static_cast<float>(d_u);
    d_sigma(i) = static_cast<float>(d_u * (b.lcf(i) - mu) / sigma);
  }
  // One estimate per minibatch (their weighted gradients do not change between epochs), then
  // lcf_epochs passes of Adam ascent steps over them.
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  shuffle(idx, rng_);
  std::vector<std::pair<double, double>> grads;
  double mean_d_mu = 0.0;
  for (size_t begin = 0; begin < idx.size(); begin += config_.minibatch) {
    const size_t end = std::min(idx.size(), begin + static_cast<size_t>(config_.minibatch));
    const Mat<float> obs = gather_cols(b.obs, idx, begin, end);
    const Mat<float> act = gather_cols(b.actions, idx, begin, end);
    const Vec<float> w_mu = gather(d_mu, idx, begin, end),
                     w_sigma = gather(d_sigma, idx, begin, end);
    const double g_mu = dot(g1, old_log_prob_gradient(obs, {}, act, &w_mu));
    const double g_sigma = dot(g1, old_log_prob_gradient(obs, {}, act, &w_sigma));
    grads.emplace_back(g_mu * lcf_.dmean_dp(), g_sigma * lcf_.dstd_dq());
    mean_d_mu += g_mu;
  }
  std::vector<int> order(grads.size());
  std::iota(order.begin(), order.end(), 0);
  for (int epoch = 0; epoch < config_.lcf_epochs; ++epoch) {
    shuffle(order, rng_);
    for (int k : order) {
      std::vector<double> params = {lcf_.p, lcf_.q}, g = {-grads[k].first, -grads[k].second};
      if (!std::isfinite(g[0]) || !std::isfinite(g[1])) continue;  // see update()
      lcf_adam_.step(params, g);
      lcf_.p = params[0];
      lcf_.q = params[1];
    }
  }
  // Logged as lcf_s: the batch's estimate of dJ_G/dmu (per unit step size).
  return grads.empty() ? 0.0 : mean_d_mu / static_cast<double>(grads.size());
}

}  // namespace copo::learner

namespace copo::learner {
namespace {

const char* kNetworkNames[4] = {"policy", "value_individual", "value_neighbourhood",
                                "value_global"};

void save_adam(const std::vector<double>& m, const std::vector<double>& v, long steps,
               proto::AdamState* out) {
  out->set_steps(steps);
  out->mutable_first_moment()->Add(m.begin(), m.end());
  out->mutable_second_moment()->Add(v.begin(), v.end());
}

void save_rng(const Rng::State& st, proto::RngState* out) {
  for (uint64_t w : st.words) out->add_words(w);
  out->set_spare_valid(st.spare_valid);
  out->set_spare_normal(st.spare);
}

Rng::State load_rng(const proto::RngState& in) {
  if (in.words_size() != 4)
    throw CheckpointError("checkpoint: a random state has " + std::to_string(in.words_size()) +
                          " words, expected 4");
  Rng::State st;
  for (int i = 0; i < 4; ++i) st.words[i] = in.words(i);
  st.spare_valid = in.spare_valid();
  st.spare = in.spare_normal();
  return st;
}

}  // namespace

proto::Checkpoint CopoTrainer::checkpoint() const { return checkpoint_with({}); }

proto::Checkpoint CopoTrainer::checkpoint_with(const std::vector<SceneSamplingState>& envs) const {
  proto::Checkpoint c;
  c.set_format_version(kCheckpointFormat);
  *c.mutable_config() = to_proto(config_);
  for (int k = 0; k < 4; ++k) {
    const nn::Mlp<float>& net = k == 0 ? policy_ : values_[k - 1];
    proto::Network* n = c.add_networks();
    n->set_name(kNetworkNames[k]);
    n->mutable_sizes()->Add(net.sizes().begin(), net.sizes().end());
    n->mutable_params()->Add(net.params().begin(), net.params().end());
    save_adam(adams_[k].first_moment(), adams_[k].second_moment(), adams_[k].steps(),
              n->mutable_adam());
  }
  c.set_lcf_p(lcf_.p);
  c.set_lcf_q(lcf_.q);
  save_adam(lcf_adam_.first_moment(), lcf_adam_.second_moment(), lcf_adam_.steps(),
            c.mutable_lcf_adam());
  c.set_kl_coef(kl_coef_);
  c.set_iteration(iteration_);
  c.set_env_steps(env_steps_);
  c.set_agent_steps(agent_steps_);
  c.set_policy_version(iteration_);
  save_rng(rng_.state(), c.mutable_trainer_rng());
  if (envs.empty()) return c;
  save_rng(envs[0].rng, c.mutable_sampler_rng());
  c.set_next_episode_seed(envs[0].next_episode_seed);
  for (size_t k = 1; k < envs.size(); ++k) {
    save_rng(envs[k].rng, c.add_more_sampler_rngs());
    c.add_more_next_episode_seeds(envs[k].next_episode_seed);
  }
  return c;
}

void CopoTrainer::restore(const proto::Checkpoint& c) {
  check_restorable(c);
  apply_checkpoint(c);
}

void CopoTrainer::apply_checkpoint(const proto::Checkpoint& c) {
  const Rng::State trainer_rng = load_rng(c.trainer_rng());
  for (int k = 0; k < 4; ++k) {
    nn::Mlp<float>& net = k == 0 ? policy_ : values_[k - 1];
    const proto::Network& n = c.networks(k);
    std::copy(n.params().begin(), n.params().end(), net.params().begin());
    adams_[k].restore(n.adam().steps(),
                      {n.adam().first_moment().begin(), n.adam().first_moment().end()},
                      {n.adam().second_moment().begin(), n.adam().second_moment().end()});
  }
  lcf_.p = c.lcf_p();
  lcf_.q = c.lcf_q();
  lcf_adam_.restore(c.lcf_adam().steps(),
                    {c.lcf_adam().first_moment().begin(), c.lcf_adam().first_moment().end()},
                    {c.lcf_adam().second_moment().begin(), c.lcf_adam().second_moment().end()});
  kl_coef_ = c.kl_coef();
  iteration_ = c.iteration();
  env_steps_ = c.env_steps();
  agent_steps_ = c.agent_steps();
  rng_.set_state(trainer_rng);
}

void CopoTrainer::check_restorable(const proto::Checkpoint& c) const {
  const TrainConfig saved = from_saved_proto(c.config());
  if (saved.scene.scene != config_.scene.scene)
    throw CheckpointError("checkpoint is for scene '" + saved.scene.scene +
                          "', this run trains on '" + config_.scene.scene + "'");
  if (saved.algorithm != config_.algorithm)
    throw CheckpointError(std::string("checkpoint is for algorithm '") +
                          algorithm_name(saved.algorithm) + "', this run uses '" +
                          algorithm_name(config_.algorithm) + "'");
  if (const std::string d = training_difference(saved, config_); !d.empty())
    throw CheckpointError("checkpoint was trained with other settings (" + d +
                          "); resume with the run's own config");
  if (c.networks_size() != 4)
    throw CheckpointError("checkpoint has " + std::to_string(c.networks_size()) +
                          " networks, expected 4");
  // Check everything before changing anything.
  for (int k = 0; k < 4; ++k) {
    const nn::Mlp<float>& net = k == 0 ? policy_ : values_[k - 1];
    const proto::Network& n = c.networks(k);
    if (n.name() != kNetworkNames[k])
      throw CheckpointError("checkpoint network " + std::to_string(k) + " is '" + n.name() +
                            "', expected '" + kNetworkNames[k] + "'");
    if (std::vector<int>(n.sizes().begin(), n.sizes().end()) != net.sizes())
      throw CheckpointError(
          "checkpoint network '" + n.name() +
          "' has other layer sizes than this run's (observation size or hidden units differ)");
    if (static_cast<size_t>(n.params_size()) != net.num_params() ||
        static_cast<size_t>(n.adam().first_moment_size()) != net.num_params() ||
        static_cast<size_t>(n.adam().second_moment_size()) != net.num_params())
      throw CheckpointError("checkpoint network '" + n.name() +
                            "' has a wrong number of parameters");
    for (float p : n.params())
      if (!std::isfinite(p))
        throw CheckpointError("checkpoint network '" + n.name() + "' has non-finite parameters");
  }
  if (c.lcf_adam().first_moment_size() != 2 || c.lcf_adam().second_moment_size() != 2)
    throw CheckpointError("checkpoint LCF optimiser state has the wrong size");
  load_rng(c.trainer_rng());  // the random states' sizes
  sampling_state(c);
}

std::vector<SceneSamplingState> CopoTrainer::sampling_state(const proto::Checkpoint& c) {
  if (c.more_sampler_rngs_size() != c.more_next_episode_seeds_size())
    throw CheckpointError(
        "checkpoint: the scenes' random states and episode seeds differ in number");
  std::vector<SceneSamplingState> envs;
  if (!c.has_sampler_rng()) return envs;
  envs.push_back({load_rng(c.sampler_rng()), c.next_episode_seed()});
  for (int k = 0; k < c.more_sampler_rngs_size(); ++k)
    envs.push_back({load_rng(c.more_sampler_rngs(k)), c.more_next_episode_seeds(k)});
  return envs;
}

}  // namespace copo::learner
