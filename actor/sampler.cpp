#include "actor/sampler.h"

#include <stdexcept>
#include <string>

namespace copo::learner {

uint64_t sampling_seed(uint64_t seed, int stream, int env) {
  if (stream == 0 && env == 0) return seed;
  return seed * 1000003ULL + 7919ULL * (static_cast<uint64_t>(stream) * 64 + env + 1);
}

Sampler::Sampler(const TrainConfig& config, int stream)
    : config_(config), fragment_length_(config.fragment_steps()) {
  for (int k = 0; k < config.num_envs; ++k) {
    TrainConfig ck = config;
    ck.seed = sampling_seed(config.seed, stream, k);
    envs_.push_back(std::make_unique<RolloutCollector>(ck));
    envs_.back()->set_steps_per_collect(fragment_length_);
  }
}

void Sampler::collect_fragment(const nn::Mlp<float>& policy, const LcfDistribution& lcf,
                               Batch& out) {
  envs_[next_]->collect(policy, lcf, out);
  out.metrics.ended_by_source = {{next_, out.metrics.ended}};
  next_ = (next_ + 1) % num_envs();
}

void Sampler::collect_batch(const nn::Mlp<float>& policy, const LcfDistribution& lcf, Batch& out) {
  const long want = config_.batch_env_steps();
  // One fragment per batch (the single-scene layout): sampled in place.
  if (fragment_length_ >= want) {
    collect_fragment(policy, lcf, out);
    return;
  }
  // The fragments first, then one concatenation (buffers kept across batches).
  long steps = 0;
  size_t count = 0;
  while (steps < want) {
    if (fragments_.size() <= count) fragments_.emplace_back();
    collect_fragment(policy, lcf, fragments_[count]);
    steps += fragments_[count++].env_steps;
  }
  std::vector<const Batch*> parts;
  for (size_t k = 0; k < count; ++k) parts.push_back(&fragments_[k]);
  concat_batches(parts, out);
}

void Sampler::set_num_agents(int n) {
  for (auto& e : envs_) e->set_num_agents(n);
}

void Sampler::set_fragment_length(int n) {
  if (n < 1) throw std::invalid_argument("fragment length must be positive");
  fragment_length_ = n;
  for (auto& e : envs_) e->set_steps_per_collect(n);
}

std::vector<Sampler::EnvState> Sampler::state() const {
  std::vector<EnvState> s;
  for (const auto& e : envs_) s.push_back({e->rng().state(), e->next_episode_seed()});
  return s;
}

void Sampler::restore(const std::vector<EnvState>& state) {
  if (state.size() != envs_.size())
    throw std::invalid_argument("sampling state of " + std::to_string(state.size()) +
                                " scenes for a sampler of " + std::to_string(envs_.size()));
  for (size_t k = 0; k < envs_.size(); ++k)
    envs_[k]->restore(state[k].rng, state[k].next_episode_seed);
  next_ = 0;
}

}  // namespace copo::learner
