#include "actor/evaluation.h"

#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "actor/policy_driver.h"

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
  using sim::Termination;
  auto rate = [&](Termination t) {
    return over([t](const EpisodeOutcome& e) { return e.ended.rate(t); });
  };
  s.success = rate(Termination::kSuccess);
  s.crash = rate(Termination::kCrash);
  s.out_of_road = rate(Termination::kOutOfRoad);
  s.max_step = rate(Termination::kMaxStep);
  s.reward = over([](const EpisodeOutcome& e) { return e.reward_mean(); });
  s.efficiency = over([](const EpisodeOutcome& e) { return e.efficiency(); });
  s.safety = over([](const EpisodeOutcome& e) { return e.safety(); });
  s.failures = over([](const EpisodeOutcome& e) { return double(e.ended.failures()); });
  s.speed_kmh = over([](const EpisodeOutcome& e) { return e.speed_kmh_mean(); });
  s.life = over([](const EpisodeOutcome& e) { return e.life_mean(); });
  s.success_life = over([](const EpisodeOutcome& e) { return e.success_life_mean(); });
  s.agents = over([](const EpisodeOutcome& e) { return double(e.agents_appeared); });
  std::array<long, sim::kOutOfRoadCauses> by_cause{};
  long outs = 0;
  for (const auto& e : s.episodes)
    for (int k = 0; k < sim::kOutOfRoadCauses; ++k) {
      by_cause[k] += e.out_by_cause[k];
      outs += e.out_by_cause[k];
    }
  for (int k = 0; k < sim::kOutOfRoadCauses && outs > 0; ++k)
    s.out_cause_share[k] = double(by_cause[k]) / outs;
  return s;
}

EpisodeOutcome run_episode(sim::Scene& scene, const TrainConfig& config,
                           const nn::Mlp<float>& policy, const LcfDistribution& lcf, uint64_t seed,
                           Rng& rng, const StepObserver& observer) {
  PolicyDriver driver(config, policy, lcf, scene.obs_dim(), rng);
  EpisodeOutcome out;
  std::unordered_map<sim::AgentId, double> reward;  // each agent's return so far
  auto adopt = [&](const sim::StepResult& r) {
    out.agents_appeared += driver.adopt(r);
    for (const auto& a : r.agents)
      if (a.spawned) reward[a.id] = 0.0;
  };
  adopt(scene.reset(seed));
  std::vector<sim::AgentAction> actions;
  while (true) {
    driver.act(scene.last(), actions);
    const sim::StepResult& r = scene.step(actions);
    ++out.steps;
    for (const auto& a : r.agents) {
      if (a.spawned) continue;
      reward[a.id] += a.reward;
      out.speed_kmh_sum += a.info.speed_kmh;
      ++out.agent_steps;
      if (!a.done) continue;
      out.ended.add(a.info.termination);
      out.reward_sum += reward[a.id];
      out.life_steps += a.info.age;
      if (a.info.termination == sim::Termination::kSuccess) out.success_life_steps += a.info.age;
      if (a.info.termination == sim::Termination::kOutOfRoad)
        ++out.out_by_cause[static_cast<int>(a.info.out_cause)];
    }
    adopt(r);
    if (observer) observer(scene, r);
    if (r.episode_done) break;
  }
  return out;
}

}  // namespace copo::learner
