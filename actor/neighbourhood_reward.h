#pragma once
// The neighbourhood reward r^N of one env step: the mean reward of the other agents within the
// radius, by one of two rules for who counts as a neighbour.
//   kActed (this project's first rule): every agent that acted this step, those ending now
//     included; newborns do not count.
//   kActiveAfterStep (the authors' code: MetaDrive's active vehicles after the step): agents
//     still active after the step, newborns included with reward 0; an agent that ends at this
//     step is nobody's neighbour and its own r^N is 0.
#include <string>
#include <vector>

#include "sim/scene.h"

namespace copo::learner {

enum class NeighbourhoodRule { kActed, kActiveAfterStep };

// "acted" or "active_after_step"; throws std::invalid_argument otherwise.
NeighbourhoodRule parse_neighbourhood_rule(const std::string& name);

// r^N of every agent of `step` that acted (not spawned), in the order of step.agents, into
// `out`; `candidates` is scratch. Both keep their capacity, so the step loop allocates nothing.
void neighbourhood_rewards(const sim::StepResult& step, double radius, NeighbourhoodRule rule,
                           std::vector<float>& out, std::vector<const sim::AgentStep*>& candidates);
// The global reward r^G of the step: the mean reward of every agent that acted (0 when none).
double global_reward(const sim::StepResult& step);
// The same, returned (tests).
std::vector<float> neighbourhood_rewards(const sim::StepResult& step, double radius,
                                         NeighbourhoodRule rule);

}  // namespace copo::learner
