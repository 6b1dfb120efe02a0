#pragma once
// Generalised advantage estimation for one agent's trajectory segment:
//   delta_t = r_t + gamma V(o_{t+1}) - V(o_t),  A_t = sum_k (gamma lambda)^k delta_{t+k},
//   value target R_t = A_t + V(o_t).
// `bootstrap` is V of the observation after the last step: 0 when the agent terminated, the
// value of its last observation when the segment was cut by the batch boundary.
#include <span>
#include <stdexcept>

namespace copo::learner {

template <typename S>
void compute_gae(std::span<const S> rewards, std::span<const S> values, S bootstrap, double gamma,
                 double lambda, std::span<S> advantages, std::span<S> targets) {
  const size_t n = rewards.size();
  if (values.size() != n || advantages.size() != n || targets.size() != n)
    throw std::invalid_argument(
        "compute_gae: rewards, values, advantages and targets differ in length");
  double next_value = static_cast<double>(bootstrap);
  double running = 0.0;
  for (size_t i = n; i-- > 0;) {
    const double delta = rewards[i] + gamma * next_value - values[i];
    running = delta + gamma * lambda * running;
    advantages[i] = static_cast<S>(running);
    targets[i] = static_cast<S>(running + values[i]);
    next_value = values[i];
  }
}

}  // namespace copo::learner
