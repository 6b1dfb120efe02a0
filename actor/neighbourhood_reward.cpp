#include "actor/neighbourhood_reward.h"

#include <stdexcept>

#include "sim/radius_query.h"

namespace copo::learner {

NeighbourhoodRule parse_neighbourhood_rule(const std::string& name) {
  if (name == "acted") return NeighbourhoodRule::kActed;
  if (name == "active_after_step") return NeighbourhoodRule::kActiveAfterStep;
  throw std::invalid_argument("neighbourhood must be acted or active_after_step, got '" + name +
                              "'");
}

double global_reward(const sim::StepResult& step) {
  double sum = 0.0;
  int acted = 0;
  for (const auto& a : step.agents)
    if (!a.spawned) {
      sum += a.reward;
      ++acted;
    }
  return acted > 0 ? sum / static_cast<double>(acted) : 0.0;
}

std::vector<float> neighbourhood_rewards(const sim::StepResult& step, double radius,
                                         NeighbourhoodRule rule) {
  std::vector<float> out;
  std::vector<const sim::AgentStep*> candidates;
  neighbourhood_rewards(step, radius, rule, out, candidates);
  return out;
}

void neighbourhood_rewards(const sim::StepResult& step, double radius, NeighbourhoodRule rule,
                           std::vector<float>& out,
                           std::vector<const sim::AgentStep*>& candidates) {
  const bool active = rule == NeighbourhoodRule::kActiveAfterStep;
  // Who may be a neighbour, and the reward each brings.
  candidates.clear();
  for (const auto& b : step.agents)
    if (active ? !b.done : !b.spawned) candidates.push_back(&b);
  out.clear();
  for (const auto& a : step.agents) {
    if (a.spawned) continue;
    double sum = 0.0;
    int count = 0;
    if (!(active && a.done)) {
      const sim::RadiusQuery near(a.info.x, a.info.y, radius);
      for (const auto* b : candidates) {
        if (b == &a) continue;
        if (near.contains(b->info.x, b->info.y)) {
          sum += b->spawned ? 0.0 : b->reward;
          ++count;
        }
      }
    }
    out.push_back(count > 0 ? static_cast<float>(sum / count) : 0.0f);
  }
}

}  // namespace copo::learner
