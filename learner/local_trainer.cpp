#include "learner/local_trainer.h"

#include <chrono>

#include "learner/checkpoint.h"

namespace copo::learner {

LocalTrainer::LocalTrainer(const TrainConfig& config) : CopoTrainer(config), sampler_(config) {
  if (sampler_.obs_dim() != inputs().obs_dim || sampler_.critic_dim() != inputs().critic_dim)
    throw std::logic_error("the sampler's observation sizes are not the trainer's");
}

IterationStats LocalTrainer::train_iteration() {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const TrainConfig& c = config();
  if (c.algorithm == Algorithm::kCl)
    sampler_.set_num_agents(curriculum_agents(c.scene.num_agents, env_steps(), c.max_env_steps));
  sampler_.collect_batch(policy(), lcf(), batch_);
  const auto t1 = Clock::now();
  IterationStats st = train_on(batch_);
  st.sample_seconds = std::chrono::duration<double>(t1 - t0).count();
  return st;
}

proto::Checkpoint LocalTrainer::checkpoint() const { return checkpoint_with(sampler_.state()); }

void LocalTrainer::restore(const proto::Checkpoint& ckpt) {
  check_restorable(ckpt);  // names a differing setting first (num_envs among them)
  const std::vector<SceneSamplingState> envs = sampling_state(ckpt);
  if (!envs.empty() && static_cast<int>(envs.size()) != sampler_.num_envs())
    throw CheckpointError("checkpoint has the sampling state of " + std::to_string(envs.size()) +
                          " scenes, this run has " + std::to_string(sampler_.num_envs()));
  apply_checkpoint(ckpt);
  if (!envs.empty()) sampler_.restore(envs);
}

}  // namespace copo::learner
