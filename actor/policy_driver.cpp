#include "actor/policy_driver.h"

#include <stdexcept>
#include <string>

#include "common/rl/gaussian_policy.h"

namespace copo::learner {

PolicyDriver::PolicyDriver(const TrainConfig& config, const nn::Mlp<float>& policy,
                           const LcfDistribution& lcf, int obs_dim, Rng& rng)
    : policy_(policy), lcf_(lcf), rng_(rng), with_lcf_(config.uses_lcf()), obs_dim_(obs_dim) {
  const int in = obs_dim + (with_lcf_ ? 1 : 0);
  if (static_cast<int>(policy.input_size()) != in)
    throw std::invalid_argument("the policy takes " + std::to_string(policy.input_size()) +
                                " inputs, the scene gives " + std::to_string(in));
}

int PolicyDriver::adopt(const sim::StepResult& r) {
  int n = 0;
  for (const auto& a : r.agents)
    if (a.spawned) {
      u_[a.id] = with_lcf_ ? lcf_.sample(rng_) : 0.0;
      ++n;
    }
  return n;
}

void PolicyDriver::act(const sim::StepResult& last, std::vector<sim::AgentAction>& actions) {
  const int d = obs_dim_;
  alive_.clear();
  for (const auto& a : last.agents)
    if (!a.done) alive_.push_back(&a);
  const int n = static_cast<int>(alive_.size());
  x_.resize(d + (with_lcf_ ? 1 : 0), n);
  for (int c = 0; c < n; ++c) {
    std::copy(alive_[c]->obs, alive_[c]->obs + d, x_.col(c).data());
    if (with_lcf_) x_(d, c) = static_cast<float>(LcfDistribution::feature(u_.at(alive_[c]->id)));
  }
  actions.clear();
  if (n == 0) return;
  const auto y = policy_.infer(x_, ws_);
  for (int c = 0; c < n; ++c) {
    // Stochastic actions, as sampled in training (the scene clips them).
    float a[2];
    sample_gaussian<float>(y.col(c), 2, rng_, a);
    actions.push_back({alive_[c]->id, {a[0], a[1]}});
  }
}

}  // namespace copo::learner
