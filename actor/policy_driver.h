#pragma once
// Drives a scene's learning agents with a trained population, as evaluation does: each agent
// draws its LCF when it spawns (if the algorithm has one), and every step each alive agent
// samples a stochastic action from the shared policy. Used by evaluation episodes and by
// copo_render with a trained policy.
#include <unordered_map>
#include <vector>

#include "actor/train_config.h"
#include "common/nn/mlp.h"
#include "common/random.h"
#include "common/rl/gaussian_policy.h"
#include "common/rl/lcf.h"
#include "sim/scene.h"

namespace copo::learner {

class PolicyDriver {
 public:
  // `config` says whether the policy sees the LCF feature; the policy's input size must be
  // `obs_dim` (+1 with LCF), else std::invalid_argument. Keeps references to all three.
  PolicyDriver(const TrainConfig& config, const nn::Mlp<float>& policy, const LcfDistribution& lcf,
               int obs_dim, Rng& rng);
  // Draws the LCF of every agent that spawned in `r`; returns how many did.
  int adopt(const sim::StepResult& r);
  // The actions of the agents alive in `last` (all adopted).
  void act(const sim::StepResult& last, std::vector<sim::AgentAction>& actions);

 private:
  const nn::Mlp<float>& policy_;
  const LcfDistribution& lcf_;
  Rng& rng_;
  bool with_lcf_;
  int obs_dim_;
  std::unordered_map<sim::AgentId, double> u_;
  std::vector<const sim::AgentStep*> alive_;
  Mat<float> x_;
  nn::Mlp<float>::Workspace ws_;
};

}  // namespace copo::learner
