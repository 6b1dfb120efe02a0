#pragma once
// Evaluation of a trained population (seed paper's protocol): whole episodes with stochastic
// actions, every new agent's LCF drawn from the learned distribution, metrics per episode over
// the learning agents that ended in it (rule-based vehicles of a mixed population excluded).
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "actor/train_config.h"
#include "common/nn/mlp.h"
#include "common/random.h"
#include "common/rl/gaussian_policy.h"
#include "common/rl/lcf.h"
#include "sim/scene.h"

namespace copo::learner {

struct EpisodeOutcome {
  sim::TerminationTally ended;  // the learning agents that ended
  long agents_appeared = 0;
  double reward_sum = 0;  // summed over the ended agents' lives
  int steps = 0;
  // Driving style, for comparison with the authors' evaluations: speed over every step of a
  // learning agent, and the lives (steps from spawn to end) of the ended ones.
  double speed_kmh_sum = 0;
  long agent_steps = 0;
  long life_steps = 0, success_life_steps = 0;
  // The out-of-road endings by cause (sim::OutOfRoadCause).
  std::array<long, sim::kOutOfRoadCauses> out_by_cause{};
  double speed_kmh_mean() const { return agent_steps ? speed_kmh_sum / agent_steps : 0.0; }
  double life_mean() const { return ended.total() ? double(life_steps) / ended.total() : 0.0; }
  double success_life_mean() const {
    const long n = ended.count(sim::Termination::kSuccess);
    return n ? double(success_life_steps) / n : 0.0;
  }
  double reward_mean() const { return ended.total() ? reward_sum / ended.total() : 0.0; }
  // The spec's definitions: (successes - crashes - out of road) / 1000, and -(failures).
  double efficiency() const {
    return double(ended.count(sim::Termination::kSuccess) - ended.failures()) / 1000.0;
  }
  double safety() const { return -double(ended.failures()); }
};

struct MeanStd {
  double mean = 0, std = 0;
};

struct EvaluationSummary {
  std::vector<EpisodeOutcome> episodes;
  MeanStd success, crash, out_of_road, max_step, reward, efficiency, safety, failures;
  MeanStd speed_kmh, life, success_life, agents;  // per-episode means; agents: that appeared
  // Shares of the out-of-road endings by cause, over all episodes.
  std::array<double, sim::kOutOfRoadCauses> out_cause_share{};
};

MeanStd mean_std(const std::vector<double>& x);
EvaluationSummary summarise(std::vector<EpisodeOutcome> episodes);

// Called after every step with the scene (pictures); may be empty.
using StepObserver = std::function<void(const sim::Scene&, const sim::StepResult&)>;

// Runs one episode of `scene` from `seed` with the shared policy. `config` says whether the
// policy sees the LCF feature; the policy's input size must be the scene's obs (+1 with LCF).
EpisodeOutcome run_episode(sim::Scene& scene, const TrainConfig& config,
                           const nn::Mlp<float>& policy, const LcfDistribution& lcf, uint64_t seed,
                           Rng& rng, const StepObserver& observer = {});

}  // namespace copo::learner
