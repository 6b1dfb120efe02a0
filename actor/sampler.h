#pragma once
// The sampling layout of one sampler (copo_train, or one actor): TrainConfig::num_envs scenes,
// each with its own RolloutCollector and seeds, stepped in turn for one fragment of
// TrainConfig::fragment_steps() env steps each. Every trajectory is cut at a fragment's end and
// bootstraps there; a scene's episodes continue across its fragments. A train batch is the
// fragments of whole rounds (TrainConfig::batch_env_steps()), concatenated in turn order, so a
// synchronous distributed run that concatenates the same fragments in the same order trains on
// the same batch.
#include <memory>
#include <vector>

#include "actor/rollout.h"

namespace copo::learner {

// Seed of scene `env` of sampler `stream` (copo_train and actor 0 are stream 0). Stream 0's first
// scene keeps the config's own seed, so that one scene reproduces the single-scene layout; every
// other (stream, scene) pair gets an independent stream.
uint64_t sampling_seed(uint64_t seed, int stream, int env);

class Sampler {
 public:
  Sampler(const TrainConfig& config, int stream = 0);
  int obs_dim() const { return envs_[0]->obs_dim(); }
  int critic_dim() const { return envs_[0]->critic_dim(); }
  int num_envs() const { return static_cast<int>(envs_.size()); }
  int fragment_length() const { return fragment_length_; }
  int num_agents() const { return envs_[0]->num_agents(); }
  // The scene whose turn is next.
  int next_env() const { return next_; }

  // One fragment from the scene whose turn it is.
  void collect_fragment(const nn::Mlp<float>& policy, const LcfDistribution& lcf, Batch& out);
  // A train batch: config.batch_env_steps() env steps, whole rounds from the next scene on.
  void collect_batch(const nn::Mlp<float>& policy, const LcfDistribution& lcf, Batch& out);

  // Replaces every scene's agent count (curriculum); takes effect at each one's next episode.
  void set_num_agents(int n);
  // Another fragment length (an actor's --fragment-length, or its synchronous share).
  void set_fragment_length(int n);
  RolloutCollector& env(int k) { return *envs_.at(k); }

  // Sampling state for checkpoints: each scene's random state and next episode seed. Restoring
  // starts a fresh episode in every scene and gives the turn to scene 0.
  using EnvState = SceneSamplingState;
  std::vector<EnvState> state() const;
  // Throws std::invalid_argument when the count differs from num_envs() (nothing changed then).
  void restore(const std::vector<EnvState>& state);

 private:
  TrainConfig config_;
  std::vector<std::unique_ptr<RolloutCollector>> envs_;
  int fragment_length_;
  int next_ = 0;
  std::vector<Batch> fragments_;  // collect_batch()'s fragments
};

}  // namespace copo::learner
