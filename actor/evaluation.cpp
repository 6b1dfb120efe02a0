#include "actor/evaluation.h"

#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace copo::learner {

MeanStd mean_std(const std::vector<double>& x) {
  MeanStd m;
  if (x.empty()) return m;
  for (double v : x) m.mean += v;
  m.mean /= x.size();
  for (double v : x) m.std += (v - m.mean) * (v - m.mean);
  m.std = std::sqrt(m.std / x.size());
  return m;
}

EvaluationSummary summarise(std::vector<EpisodeOutcome> episodes) {
  EvaluationSummary s;
  s.episodes = std::move(episodes);
  auto over = [&](auto f) {
    std::vector<double> v;
    for (const auto& e : s.episodes) v.push_back(f(e));
    return mean_std(v);
  };
  s.success = over([](const EpisodeOutcome& e) { return e.success_rate(); });
  s.crash = over([](const EpisodeOutcome& e) { return e.crash_rate(); });
  s.out_of_road = over([](const EpisodeOutcome& e) { return e.out_of_road_rate(); });
  s.max_step = over([](const EpisodeOutcome& e) { return e.max_step_rate(); });
  s.reward = over([](const EpisodeOutcome& e) { return e.reward_mean(); });
  s.efficiency = over([](const EpisodeOutcome& e) { return e.efficiency(); });
  s.safety = over([](const EpisodeOutcome& e) { return e.safety(); });
  s.failures = over([](const EpisodeOutcome& e) { return double(e.crashes + e.out_of_road); });
  return s;
}

EpisodeOutcome run_episode(sim::Scene& scene, const TrainConfig& config,
                           const nn::Mlp<float>& policy, const LcfDistribution& lcf, uint64_t seed,
                           Rng& rng, const StepObserver& observer) {
  const int d = scene.obs_dim();
  const bool with_lcf = config.uses_lcf();
  const int in = d + (with_lcf ? 1 : 0);
  if (static_cast<int>(policy.input_size()) != in)
    throw std::invalid_argument("evaluation: the policy takes " +
                                std::to_string(policy.input_size()) + " inputs, the scene gives " +
                                std::to_string(in));
  EpisodeOutcome out;
  std::unordered_map<sim::AgentId, double> u, reward;
  auto adopt = [&](const sim::StepResult& r) {
    for (const auto& a : r.agents)
      if (a.spawned) {
        u[a.id] = with_lcf ? lcf.sample(rng) : 0.0;
        reward[a.id] = 0.0;
        ++out.agents_appeared;
      }
  };
  adopt(scene.reset(seed));
  std::vector<const sim::AgentStep*> alive;
  std::vector<sim::AgentAction> actions;
  Mat<float> x;
  nn::Mlp<float>::Workspace ws;
  while (true) {
    const sim::StepResult& last = scene.last();
    alive.clear();
    for (const auto& a : last.agents)
      if (!a.done) alive.push_back(&a);
    const int n = static_cast<int>(alive.size());
    x.resize(in, n);
    for (int c = 0; c < n; ++c) {
      std::copy(alive[c]->obs, alive[c]->obs + d, x.col(c).data());
      if (with_lcf) x(d, c) = static_cast<float>(LcfDistribution::feature(u.at(alive[c]->id)));
    }
    actions.clear();
    if (n > 0) {
      const auto y = policy.infer(x, ws);
      for (int c = 0; c < n; ++c) {
        // Stochastic actions, as sampled in training (the scene clips them).
        const double steer = y(0, c) + std::exp(y(2, c)) * rng.normal();
        const double throttle = y(1, c) + std::exp(y(3, c)) * rng.normal();
        actions.push_back(
            {alive[c]->id, {static_cast<float>(steer), static_cast<float>(throttle)}});
      }
    }
    const sim::StepResult& r = scene.step(actions);
    ++out.steps;
    for (const auto& a : r.agents) {
      if (a.spawned) continue;
      reward[a.id] += a.reward;
      if (!a.done) continue;
      ++out.agents_ended;
      out.reward_sum += reward[a.id];
      switch (a.info.termination) {
        case sim::Termination::kSuccess:
          ++out.successes;
          break;
        case sim::Termination::kCrash:
          ++out.crashes;
          break;
        case sim::Termination::kOutOfRoad:
          ++out.out_of_road;
          break;
        case sim::Termination::kMaxStep:
          ++out.max_step;
          break;
        default:
          break;
      }
    }
    adopt(r);
    if (observer) observer(scene, r);
    if (r.episode_done) break;
  }
  return out;
}

}  // namespace copo::learner
