#pragma once
// Sampling: steps a scene with the shared policy, one action per alive agent, and assembles the
// train batch as one contiguous segment per agent trajectory (agents come and go; a segment ends
// when its agent ends, or is cut by the batch boundary and then bootstraps from the agent's
// latest observation). Also computes the neighbourhood and global rewards of each step. The
// actor process will reuse this code.
#include <map>
#include <memory>
#include <span>
#include <unordered_map>
#include <vector>

#include "actor/neighbourhood_reward.h"
#include "actor/train_config.h"
#include "common/nn/dnnl_mlp.h"
#include "common/nn/mlp.h"
#include "common/random.h"
#include "common/rl/gaussian_policy.h"
#include "common/rl/lcf.h"
#include "sim/scene.h"
#include "sim/termination_tally.h"

namespace copo::learner {

enum Stream { kIndividual = 0, kNeighbourhood = 1, kGlobal = 2 };

struct Segment {
  int start = 0;  // first column in the batch
  int length = 0;
  bool terminated = false;  // the agent ended: bootstrap 0
  int bootstrap = -1;       // column of Batch::bootstrap_obs when cut
};

struct EpisodeMetrics {
  sim::TerminationTally ended;
  double reward_sum = 0.0;  // summed over ended agents' whole lives
  long episodes = 0;
  // `ended` split by where the lives were lived: the sampler's scene index (copo_train) or the
  // actor id (copo_learner). Set by whoever knows the source, merged by concat_batches; it tells
  // a burst of bad endings in one scene or actor from one in all of them.
  std::map<long, sim::TerminationTally> ended_by_source;
};

struct Batch {
  int obs_dim = 0;
  Mat<float> obs;      // obs_dim x N
  Mat<float> actions;  // 2 x N (unclipped samples)
  Vec<float> logp;     // behaviour log-probabilities
  Vec<float> rewards[3];
  Vec<float> lcf;  // the agent's u for every transition (0 without LCF)
  // Where each transition comes from: env step within the batch, agent id, and the agent's
  // position when it observed (for neighbour alignment checks and pictures).
  std::vector<int> step_of;
  std::vector<sim::AgentId> agent_of;
  Mat<float> position;  // 2 x N
  std::vector<Segment> segments;
  Mat<float> bootstrap_obs;  // obs_dim x (cut segments)
  // Critic inputs when they differ from the observations (MFPO, CCPPO); empty otherwise.
  int critic_dim = 0;
  Mat<float> critic_obs, bootstrap_critic_obs;
  long env_steps = 0;
  EpisodeMetrics metrics;
  int size() const { return static_cast<int>(obs.cols()); }
};

// `parts` one after another in `out` (segments and bootstrap indices re-based, metrics and env
// steps added), each copied once.
void concat_batches(std::span<const Batch* const> parts, Batch& out);

// A scene's sampling state, as checkpoints keep it: its random state and next episode seed.
struct SceneSamplingState {
  Rng::State rng;
  uint64_t next_episode_seed = 0;
};
// Appends src to dst (the same, for two).
void append_batch(Batch& dst, const Batch& src);

class RolloutCollector {
 public:
  explicit RolloutCollector(const TrainConfig& config);
  int obs_dim() const { return obs_dim_; }
  // Inputs of the value networks: obs_dim, or the MFPO / CCPPO critic features.
  int critic_dim() const { return critic_dim_; }
  int scene_obs_dim() const { return scene_->obs_dim(); }
  // Samples config.env_steps_per_batch env steps (episodes continue across batches).
  void collect(const nn::Mlp<float>& policy, const LcfDistribution& lcf, Batch& out);
  // Replaces the scene's agent count (curriculum); takes effect at the next episode.
  void set_num_agents(int n);
  int num_agents() const { return config_.scene.num_agents; }
  // Env steps of each collect() (the actors' fragment length).
  void set_steps_per_collect(int n) { config_.env_steps_per_batch = n; }
  // Sampling state for checkpoints; restoring it starts a fresh episode with the next seed.
  Rng& rng() { return rng_; }
  const Rng& rng() const { return rng_; }
  uint64_t next_episode_seed() const { return episode_seed_; }
  void restore(const Rng::State& rng, uint64_t next_episode_seed);

 private:
  // An agent's transitions not yet flushed into the batch, in flat per-field buffers (they grow
  // once per agent and are reused, so a step allocates nothing per transition).
  struct Pending {
    double u = 0.0;
    double reward_sum = 0.0;
    int count = 0;
    std::vector<float> obs, critic, actions, logp, rewards[3], position;
    std::vector<int> steps;
    void clear() {
      count = 0;
      for (auto* v :
           {&obs, &critic, &actions, &logp, &rewards[0], &rewards[1], &rewards[2], &position})
        v->clear();
      steps.clear();
    }
  };
  void start_episode(const LcfDistribution& lcf);
  void adopt_new_agents(const sim::StepResult& r, const LcfDistribution& lcf);
  void observation(const sim::AgentStep& a, float* out) const;
  void flush(sim::AgentId id, bool terminated, Batch& out, const float* bootstrap_obs,
             const float* bootstrap_critic);
  // The critic input of agent column `self` among the alive agents: its observation, then the
  // mean-field or nearest-neighbour features (positions and observations at the same step;
  // `actions` may be null, then neighbours' actions count as 0).
  // `actions`: 2 x alive.size() column-major, or null.
  void critic_features(const std::vector<const sim::AgentStep*>& alive,
                       const Eigen::Ref<const Mat<float>>& x, const float* actions, int self,
                       float* out) const;

  TrainConfig config_;
  NeighbourhoodRule neighbourhood_rule_;
  std::unique_ptr<sim::Scene> scene_;
  Rng rng_;
  uint64_t episode_seed_;
  int obs_dim_;
  int critic_dim_;
  bool episode_running_ = false;
  std::unordered_map<sim::AgentId, Pending> pending_;
  nn::Mlp<float>::Workspace ws_;
  // Inference through oneDNN in fp32 (matmul "onednn"; tests/bench/copo_learner_bench measures
  // it ~4x faster than Eigen's for a scene's agents); created at the first collect().
  std::unique_ptr<nn::DnnlMlp> fast_policy_;
  // Column buffers grown while collecting, copied into the Batch at the end.
  std::vector<float> obs_, actions_, logp_, rewards_[3], lcf_, boot_, critic_, boot_critic_,
      position_;
  std::vector<int> step_of_;
  std::vector<sim::AgentId> agent_of_;
};

}  // namespace copo::learner
