#include "vector_env.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace copo::python {

VectorEnv::VectorEnv(const sim::SceneConfig& config, int num_envs, int threads,
                     double neighbourhood_radius)
    : threads_(std::max(1, threads)), radius_(neighbourhood_radius) {
  if (num_envs < 1) throw std::invalid_argument("num_envs must be at least 1");
  for (int e = 0; e < num_envs; ++e) scenes_.push_back(std::make_unique<sim::Scene>(config));
  max_agents_ = 2 * scenes_[0]->config().num_agents;
  obs_dim_ = scenes_[0]->obs_dim();
  const size_t slots = static_cast<size_t>(num_envs) * max_agents_;
  obs.assign(slots * obs_dim_, 0.0f);
  alive.assign(slots, 0);
  valid.assign(slots, 0);
  ids.assign(slots, -1);
  rewards.assign(slots, 0.0f);
  neighbourhood.assign(slots, 0.0f);
  global.assign(slots, 0.0f);
  terminated.assign(slots, 0);
  truncated.assign(slots, 0);
  termination.assign(slots, 0);
  spawned.assign(slots, 0);
  episode_reset.assign(num_envs, 0);
  episode_seed.assign(num_envs, 0);
  slot_of_id_.resize(num_envs);
  needs_reset_.assign(num_envs, 1);
  actions_.resize(num_envs);
  r_n_.resize(num_envs);
  candidates_.resize(num_envs);
}

void VectorEnv::reset(const std::vector<uint64_t>& seeds) {
  if (static_cast<int>(seeds.size()) != num_envs())
    throw std::invalid_argument("reset needs one seed per scene (" + std::to_string(num_envs()) +
                                "), got " + std::to_string(seeds.size()));
  for (int e = 0; e < num_envs(); ++e) {
    episode_seed[e] = static_cast<int64_t>(seeds[e]);
    write_result(e, scenes_[e]->reset(seeds[e]), true);
    needs_reset_[e] = 0;
  }
}

void VectorEnv::write_result(int e, const sim::StepResult& r, bool fresh) {
  const size_t base = static_cast<size_t>(e) * max_agents_;
  std::vector<int>& slot_of = slot_of_id_[e];
  if (fresh) slot_of.clear();
  // Slots of agents that ended last step are free again; every slot is rewritten below.
  for (int m = 0; m < max_agents_; ++m) {
    const size_t k = base + m;
    if (ids[k] >= 0 && (!alive[k] || fresh)) {
      if (!fresh) slot_of[ids[k]] = -1;
      ids[k] = -1;
    }
    valid[k] = alive[k] = terminated[k] = truncated[k] = spawned[k] = 0;
    rewards[k] = neighbourhood[k] = global[k] = 0.0f;
    termination[k] = 0;
  }
  // Rewards of the agents that acted: neighbourhood and global as the trainer computes them.
  const double g = learner::global_reward(r);
  neighbourhood_rewards(r, radius_, learner::NeighbourhoodRule::kActed, r_n_[e], candidates_[e]);
  int next_free = 0, k_acted = 0;
  for (const auto& a : r.agents) {
    if (a.id >= static_cast<int>(slot_of.size())) slot_of.resize(a.id + 1, -1);
    int m = slot_of[a.id];
    if (m < 0) {
      while (next_free < max_agents_ && ids[base + next_free] >= 0) ++next_free;
      if (next_free == max_agents_)
        throw std::logic_error("VectorEnv: more agents than slots in scene " + std::to_string(e));
      m = next_free;
      slot_of[a.id] = m;
      ids[base + m] = a.id;
    }
    const size_t k = base + m;
    std::copy(a.obs, a.obs + obs_dim_, obs.begin() + k * obs_dim_);
    valid[k] = 1;
    alive[k] = !a.done;
    spawned[k] = a.spawned;
    rewards[k] = a.reward;
    termination[k] = static_cast<int8_t>(a.info.termination);
    const bool limit = a.info.termination == sim::Termination::kMaxStep;
    terminated[k] = a.done && !limit;
    truncated[k] = a.done && limit;
    if (!a.spawned) {
      neighbourhood[k] = r_n_[e][k_acted++];
      global[k] = static_cast<float>(g);
    }
  }
  episode_reset[e] = fresh;
}

void VectorEnv::step_one(int e, const float* act) {
  if (needs_reset_[e]) {
    ++episode_seed[e];
    write_result(e, scenes_[e]->reset(static_cast<uint64_t>(episode_seed[e])), true);
    needs_reset_[e] = 0;
    return;
  }
  const size_t base = static_cast<size_t>(e) * max_agents_;
  std::vector<sim::AgentAction>& actions = actions_[e];
  actions.clear();
  for (int m = 0; m < max_agents_; ++m)
    if (alive[base + m])
      actions.push_back({ids[base + m], {act[2 * (base + m)], act[2 * (base + m) + 1]}});
  const sim::StepResult& r = scenes_[e]->step(actions);
  write_result(e, r, false);
  needs_reset_[e] = r.episode_done;
}

void VectorEnv::step(const float* actions) {
  const int n = num_envs();
  if (threads_ > 1) {
    std::vector<std::string> errors(n);
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int e = 0; e < n; ++e) {
      try {
        step_one(e, actions);
      } catch (const std::exception& ex) {
        errors[e] = ex.what();
      }
    }
    for (const std::string& err : errors)
      if (!err.empty()) throw std::runtime_error(err);
  } else {
    for (int e = 0; e < n; ++e) step_one(e, actions);
  }
}

}  // namespace copo::python
