#pragma once
// One learner: the shared policy, the individual / neighbourhood / global value networks, one
// Adam per network (equivalent to one Adam over all, Adam being element-wise), the LCF
// distribution with its own Adam, and the adaptive KL coefficient. It updates on batches sampled
// elsewhere (train_on) and builds no scene: the network sizes come from the config
// (network_inputs). learner/local_trainer.h adds a sampler for single-process training.
#include <memory>
#include <span>
#include <vector>

#include "actor/rollout.h"
#include "actor/train_config.h"
#include "common/nn/adam.h"
#include "common/nn/mlp.h"
#include "common/proto/checkpoint.pb.h"
#include "common/rl/lcf.h"
#include "learner/network_backend.h"
#include "learner/task_worker.h"

namespace copo::learner {

struct IterationStats {
  long iteration = 0;
  long env_steps = 0;    // total so far
  long agent_steps = 0;  // total so far
  long batch_agent_steps = 0;
  EpisodeMetrics metrics;
  double policy_loss = 0, value_loss[3] = {0, 0, 0}, mean_kl = 0, kl_coef = 0, clip_fraction = 0;
  bool has_lcf = false;  // the algorithm draws LCFs (CoPO); else the lcf_* fields stay 0
  double lcf_mean_deg = 0, lcf_std_deg = 0, lcf_s = 0;
  double sample_seconds = 0, update_seconds = 0;
  // |ratio - 1| at the first minibatch of the update (before any step): median and 99th
  // percentile of the ratio the loss uses, and the 99th percentile against the actors'
  // behaviour log-probabilities (they differ in bf16, where the loss uses the learner's own).
  double ratio_dev_p50 = 0, ratio_dev_p99 = 0, behaviour_ratio_dev_p99 = 0;
  long skipped_steps = 0;  // optimiser steps skipped for a non-finite gradient
};

// bf16's decoupled-PPO weight pi_proximal / pi_behaviour is truncated here.
inline constexpr double kMaxProximalWeight = 2.0;

// Advantages and value targets of a batch for one stream, from the value net's predictions.
struct StreamTargets {
  Vec<float> values, advantages, targets;
};

// GAE over every segment of `batch` for one reward stream.
StreamTargets compute_stream_targets(const Batch& batch, int stream, const Vec<float>& values,
                                     const Vec<float>& bootstrap_values, double gamma,
                                     double lambda);

// (x - mean) / max(1e-4, std); returns the raw mean and std through the pointers.
Vec<float> standardize(const Vec<float>& x, double* mean = nullptr, double* stddev = nullptr);

// The LCF objective's gradient: d mean(A_hat) / d(p, q) with A_hat_i = (cos x_i A^I_i +
// sin x_i A^N_i - m) / s_d and x_i = (mu + sigma eps_i) pi / 2 (reparameterised).
void lcf_objective_gradient(const LcfDistribution& lcf, const Vec<float>& adv_i,
                            const Vec<float>& adv_n, const std::vector<double>& eps,
                            const std::vector<int>& index, double m, double s_d, double* d_p,
                            double* d_q, double* objective = nullptr);

// Adaptive KL coefficient: x1.5 when the mean KL exceeds twice the target, x0.5 below half.
inline double adapt_kl_coef(double coef, double mean_kl, double target) {
  if (mean_kl > 2.0 * target) return coef * 1.5;
  if (mean_kl < 0.5 * target) return coef * 0.5;
  return coef;
}

class CopoTrainer {
 public:
  explicit CopoTrainer(const TrainConfig& config);
  virtual ~CopoTrainer() = default;

  // Runs the update on a given batch (tests); returns the stats of the update.
  IterationStats update(const Batch& batch);
  // One iteration on a batch sampled elsewhere (the distributed learner): update + counters.
  IterationStats train_on(const Batch& batch);

  const TrainConfig& config() const { return config_; }
  // Where the update's products run, e.g. "onednn bf16 (isa avx512_core_bf16, kernel ...)".
  std::string backend_description() const { return backend_->describe(); }
  bool bf16() const { return backend_->bf16(); }
  nn::Mlp<float>& policy() { return policy_; }
  nn::Mlp<float>& value(int stream) { return values_[stream]; }
  LcfDistribution& lcf() { return lcf_; }
  double kl_coef() const { return kl_coef_; }
  long env_steps() const { return env_steps_; }
  long iteration() const { return iteration_; }
  const NetworkInputs& inputs() const { return inputs_; }

  // Everything needed to resume (a LocalTrainer adds its sampling state). The running episode
  // is not saved: a resumed run starts the next episode (with the next seed).
  virtual proto::Checkpoint checkpoint() const;
  // Throws CheckpointError when the checkpoint does not fit this trainer (scene, algorithm,
  // network shapes) — nothing is changed then.
  virtual void restore(const proto::Checkpoint& ckpt);

 protected:
  // The checkpoint with `sampling` as its sampling state; the state a checkpoint holds (empty
  // when it has none).
  proto::Checkpoint checkpoint_with(const std::vector<SceneSamplingState>& sampling) const;
  static std::vector<SceneSamplingState> sampling_state(const proto::Checkpoint& ckpt);
  // Every check of restore(), changing nothing; throws CheckpointError.
  void check_restorable(const proto::Checkpoint& ckpt) const;
  // restore() after the checks: takes the networks, optimisers, LCF, counters, random state.
  void apply_checkpoint(const proto::Checkpoint& ckpt);

 private:
  void predict_values(const Batch& b, Vec<float> out[3], Vec<float> boot[3]);
  // The LCF step; logp_base and weights are those of the policy loss (see update()).
  double update_lcf(const Batch& b, const Vec<float>& logp_base, const Vec<float>* weights,
                    const Vec<float>& adv_i, const Vec<float>& adv_n, const Vec<float>& adv_g_std,
                    double m, double s_d);
  double update_lcf_per_sample(const Batch& b, const Vec<float>& logp_base,
                               const Vec<float>* weights, const Vec<float>& adv_i,
                               const Vec<float>& adv_n, const Vec<float>& adv_g_std, double s_d);
  // g1: the gradient of the mean clipped surrogate at the current policy over (obs, actions), or
  // over columns `cols` of the batch the backend retained (then actions, logp_base, weights and
  // advantages are those columns').
  std::vector<float> surrogate_gradient(const Mat<float>& obs, std::span<const int> cols,
                                        const Mat<float>& actions, const Vec<float>& logp_base,
                                        const Vec<float>* weights, const Vec<float>& advantages);
  // The gradient of mean_j w_j log pi_old(a_j | o_j) (w_j = 1 without weights), over obs or
  // retained columns as above.
  std::vector<float> old_log_prob_gradient(const Mat<float>& obs, std::span<const int> cols,
                                           const Mat<float>& actions, const Vec<float>* weights);
  // s = g1 . grad log pi_old over (obs, actions) or retained columns: the two gradients side by
  // side on the worker and this thread when there is one.
  double lcf_step_size(const Mat<float>& obs, std::span<const int> cols, const Mat<float>& actions,
                       const Vec<float>& logp_base, const Vec<float>* weights,
                       const Vec<float>& adv_g_std);

  TrainConfig config_;
  NetworkInputs inputs_;
  nn::Mlp<float> policy_;
  nn::Mlp<float> old_policy_;  // the policy at the start of an update (the LCF step's theta_old)
  std::vector<nn::Mlp<float>> values_;
  std::vector<nn::Adam<float>> adams_;  // policy, then the three value nets
  LcfDistribution lcf_;
  nn::Adam<double> lcf_adam_;
  double kl_coef_;
  Rng rng_;
  std::unique_ptr<NetworkBackend> backend_;
  // update_threads 2 with a backend that allows it: the second thread of the update's tasks.
  std::unique_ptr<TaskWorker> worker_;
  long env_steps_ = 0, agent_steps_ = 0, iteration_ = 0;
};

}  // namespace copo::learner
