#include "actor/rollout.h"

#include <algorithm>
#include <cmath>

#include "actor/neighbourhood_reward.h"
#include "sim/radius_query.h"

namespace copo::learner {

RolloutCollector::RolloutCollector(const TrainConfig& config)
    : config_(config),
      neighbourhood_rule_(parse_neighbourhood_rule(config.neighbourhood)),
      rng_(config.seed ^ 0xC0C0ULL),
      episode_seed_(config.seed * 1000003ULL) {
  scene_ = std::make_unique<sim::Scene>(config_.scene);
  const NetworkInputs inputs = network_inputs(config_);
  obs_dim_ = inputs.obs_dim;
  critic_dim_ = inputs.critic_dim;
  if (scene_->obs_dim() + (config_.uses_lcf() ? 1 : 0) != obs_dim_)
    throw std::logic_error("the scene's observation size is not its spec's");
}

void RolloutCollector::critic_features(const std::vector<const sim::AgentStep*>& alive,
                                       const Eigen::Ref<const Mat<float>>& x, const float* actions,
                                       int self, float* out) const {
  std::fill(out, out + critic_dim_, 0.0f);
  std::copy(x.col(self).data(), x.col(self).data() + obs_dim_, out);
  const sim::AgentStep& me = *alive[self];
  if (config_.critic_input() == CriticInput::kMeanField) {
    const sim::RadiusQuery near(me.info.x, me.info.y, config_.mean_field_radius);
    int count = 0;
    for (int j = 0; j < static_cast<int>(alive.size()); ++j) {
      if (j == self || !near.contains(alive[j]->info.x, alive[j]->info.y)) continue;
      ++count;
      for (int k = 0; k < obs_dim_; ++k) out[obs_dim_ + k] += x(k, j);
      if (actions)
        for (int k = 0; k < 2; ++k) out[2 * obs_dim_ + k] += actions[2 * j + k];
    }
    if (count > 0)
      for (int k = obs_dim_; k < critic_dim_; ++k) out[k] /= count;
    return;
  }
  // Concat: the nearest neighbours within the radius, nearest first, zero-padded.
  std::vector<std::pair<double, int>> near;
  const sim::RadiusQuery within(me.info.x, me.info.y, config_.concat_radius);
  for (int j = 0; j < static_cast<int>(alive.size()); ++j) {
    double d2 = 0.0;
    if (j != self && within.contains(alive[j]->info.x, alive[j]->info.y, &d2))
      near.push_back({d2, j});
  }
  std::sort(near.begin(), near.end());
  for (int n = 0; n < std::min<int>(config_.concat_neighbours, static_cast<int>(near.size()));
       ++n) {
    float* slot = out + obs_dim_ + n * (obs_dim_ + 2);
    const int j = near[n].second;
    std::copy(x.col(j).data(), x.col(j).data() + obs_dim_, slot);
    if (actions) {
      slot[obs_dim_] = actions[2 * j];
      slot[obs_dim_ + 1] = actions[2 * j + 1];
    }
  }
}

void RolloutCollector::set_num_agents(int n) {
  if (n == config_.scene.num_agents) return;
  config_.scene.num_agents = n;
  scene_ = std::make_unique<sim::Scene>(config_.scene);
  pending_.clear();
  episode_running_ = false;
}

void RolloutCollector::restore(const Rng::State& rng, uint64_t next_episode_seed) {
  rng_.set_state(rng);
  episode_seed_ = next_episode_seed;
  pending_.clear();
  episode_running_ = false;
}

void RolloutCollector::observation(const sim::AgentStep& a, float* out) const {
  const int d = scene_->obs_dim();
  std::copy(a.obs, a.obs + d, out);
  if (config_.uses_lcf()) out[d] = LcfDistribution::feature(pending_.at(a.id).u);
}

void RolloutCollector::adopt_new_agents(const sim::StepResult& r, const LcfDistribution& lcf) {
  for (const sim::AgentStep& a : r.agents) {
    if (!a.spawned) continue;
    Pending& p = pending_[a.id];
    p.u = config_.uses_lcf() ? lcf.sample(rng_) : 0.0;
  }
}

void RolloutCollector::start_episode(const LcfDistribution& lcf) {
  pending_.clear();
  const sim::StepResult& r = scene_->reset(episode_seed_++);
  adopt_new_agents(r, lcf);
  episode_running_ = true;
}

void RolloutCollector::flush(sim::AgentId id, bool terminated, Batch& out,
                             const float* bootstrap_obs, const float* bootstrap_critic) {
  auto it = pending_.find(id);
  if (it == pending_.end()) return;
  Pending& p = it->second;
  if (p.count > 0) {
    Segment seg;
    seg.start = static_cast<int>(logp_.size());
    seg.length = p.count;
    seg.terminated = terminated;
    auto append = [](std::vector<float>& dst, const std::vector<float>& src) {
      dst.insert(dst.end(), src.begin(), src.end());
    };
    append(obs_, p.obs);
    append(critic_, p.critic);
    append(actions_, p.actions);
    append(logp_, p.logp);
    for (int s = 0; s < 3; ++s) append(rewards_[s], p.rewards[s]);
    append(position_, p.position);
    lcf_.insert(lcf_.end(), p.count, static_cast<float>(p.u));
    step_of_.insert(step_of_.end(), p.steps.begin(), p.steps.end());
    agent_of_.insert(agent_of_.end(), p.count, id);
    if (!terminated) {
      seg.bootstrap = static_cast<int>(boot_.size() / obs_dim_);
      boot_.insert(boot_.end(), bootstrap_obs, bootstrap_obs + obs_dim_);
      if (bootstrap_critic)
        boot_critic_.insert(boot_critic_.end(), bootstrap_critic, bootstrap_critic + critic_dim_);
    }
    out.segments.push_back(seg);
    p.clear();
  }
  if (terminated) pending_.erase(it);
}

void RolloutCollector::collect(const nn::Mlp<float>& policy, const LcfDistribution& lcf,
                               Batch& out) {
  out.segments.clear();
  out.metrics = {};
  out.env_steps = 0;
  obs_.clear();
  actions_.clear();
  logp_.clear();
  for (auto& r : rewards_) r.clear();
  lcf_.clear();
  boot_.clear();
  critic_.clear();
  boot_critic_.clear();
  position_.clear();
  step_of_.clear();
  agent_of_.clear();
  const bool own_critic = config_.critic_input() == CriticInput::kOwn;
  std::vector<const sim::AgentStep*> alive;
  std::vector<float> critic_buf(critic_dim_);
  if (!episode_running_) start_episode(lcf);
  const bool fast = config_.matmul == "onednn";
  if (fast && !fast_policy_)
    fast_policy_ = std::make_unique<nn::DnnlMlp>(policy, nn::Precision::kFp32);
  else if (fast)
    fast_policy_->load(policy);

  // Per-step buffers that keep their capacity across steps.
  std::vector<float> x_buf, sampled, logps;
  std::vector<int> column_of_id;  // agent id -> column among this step's alive agents
  std::vector<sim::AgentAction> actions;
  std::vector<const sim::AgentStep*> acted, neighbour_candidates;
  std::vector<float> r_n;
  for (int t = 0; t < config_.env_steps_per_batch; ++t) {
    const sim::StepResult& last = scene_->last();
    // Batched policy forward over the alive agents.
    alive.clear();
    for (const auto& a : last.agents)
      if (!a.done) alive.push_back(&a);
    const int n = static_cast<int>(alive.size());
    x_buf.resize(static_cast<size_t>(obs_dim_) * n);
    Eigen::Map<Mat<float>> x(x_buf.data(), obs_dim_, n);
    column_of_id.assign(scene_->agents_spawned(), -1);
    for (int c = 0; c < n; ++c) {
      observation(*alive[c], x.col(c).data());
      column_of_id[alive[c]->id] = c;
    }
    actions.clear();
    sampled.resize(2 * static_cast<size_t>(n));
    logps.resize(n);
    if (n > 0) {
      const Eigen::Map<const Mat<float>> out_policy(
          fast ? fast_policy_->forward(x_buf.data(), n) : policy.infer(x, ws_).data(), 4, n);
      for (int col = 0; col < n; ++col) {
        logps[col] = static_cast<float>(
            sample_gaussian<double>(out_policy.col(col), 2, rng_, &sampled[2 * col]));
        actions.push_back({alive[col]->id, {sampled[2 * col], sampled[2 * col + 1]}});
      }
    }
    const sim::StepResult& r = scene_->step(actions);
    ++out.env_steps;
    // Rewards of the agents that acted: individual, neighbourhood (others within the radius),
    // global (mean over all that acted).
    acted.clear();
    for (const auto& a : r.agents)
      if (!a.spawned) acted.push_back(&a);
    const double global = global_reward(r);
    neighbourhood_rewards(r, config_.neighbourhood_radius, neighbourhood_rule_, r_n,
                          neighbour_candidates);
    for (size_t k = 0; k < acted.size(); ++k) {
      const sim::AgentStep* a = acted[k];
      Pending& p = pending_.at(a->id);
      const int col = column_of_id.at(a->id);
      p.obs.insert(p.obs.end(), x.col(col).data(), x.col(col).data() + obs_dim_);
      p.steps.push_back(t);
      p.position.push_back(static_cast<float>(alive[col]->info.x));
      p.position.push_back(static_cast<float>(alive[col]->info.y));
      if (!own_critic) {
        critic_features(alive, x, sampled.data(), col, critic_buf.data());
        p.critic.insert(p.critic.end(), critic_buf.begin(), critic_buf.end());
      }
      p.actions.push_back(sampled[2 * col]);
      p.actions.push_back(sampled[2 * col + 1]);
      p.logp.push_back(logps[col]);
      p.rewards[kIndividual].push_back(a->reward);
      p.rewards[kNeighbourhood].push_back(r_n[k]);
      p.rewards[kGlobal].push_back(static_cast<float>(global));
      ++p.count;
      p.reward_sum += a->reward;
      if (a->done) {
        EpisodeMetrics& m = out.metrics;
        m.ended.add(a->info.termination);
        m.reward_sum += p.reward_sum;
        flush(a->id, true, out, nullptr, nullptr);
      }
    }
    adopt_new_agents(r, lcf);
    if (r.episode_done) {
      ++out.metrics.episodes;
      start_episode(lcf);
    }
  }
  // Cut segments bootstrap from the agents' latest observations (and, for the MFPO / CCPPO
  // critics, their neighbours' at the same step, actions not taken yet counting as 0).
  alive.clear();
  for (const auto& a : scene_->last().agents)
    if (!a.done && pending_.count(a.id)) alive.push_back(&a);
  Mat<float> x(obs_dim_, static_cast<int>(alive.size()));
  for (int k = 0; k < static_cast<int>(alive.size()); ++k) observation(*alive[k], x.col(k).data());
  for (int k = 0; k < static_cast<int>(alive.size()); ++k) {
    if (!own_critic) critic_features(alive, x, nullptr, k, critic_buf.data());
    flush(alive[k]->id, false, out, x.col(k).data(), own_critic ? nullptr : critic_buf.data());
  }
  const int n = static_cast<int>(logp_.size());
  out.obs_dim = obs_dim_;
  out.obs = Eigen::Map<Mat<float>>(obs_.data(), obs_dim_, n);
  out.actions = Eigen::Map<Mat<float>>(actions_.data(), 2, n);
  out.logp = Eigen::Map<Vec<float>>(logp_.data(), n);
  for (int s = 0; s < 3; ++s) out.rewards[s] = Eigen::Map<Vec<float>>(rewards_[s].data(), n);
  out.lcf = Eigen::Map<Vec<float>>(lcf_.data(), n);
  out.bootstrap_obs =
      Eigen::Map<Mat<float>>(boot_.data(), obs_dim_, static_cast<int>(boot_.size() / obs_dim_));
  out.step_of = step_of_;
  out.agent_of = agent_of_;
  out.position = Eigen::Map<Mat<float>>(position_.data(), 2, n);
  out.critic_dim = critic_dim_;
  if (own_critic) {
    out.critic_obs.resize(0, 0);
    out.bootstrap_critic_obs.resize(0, 0);
  } else {
    out.critic_obs = Eigen::Map<Mat<float>>(critic_.data(), critic_dim_, n);
    out.bootstrap_critic_obs = Eigen::Map<Mat<float>>(
        boot_critic_.data(), critic_dim_, static_cast<int>(boot_critic_.size() / critic_dim_));
  }
}

void concat_batches(std::span<const Batch* const> parts, Batch& out) {
  out = Batch{};
  if (parts.empty()) return;
  const Batch& first = *parts.front();
  int n = 0, boots = 0;
  for (const Batch* b : parts) {
    if (b->obs_dim != first.obs_dim || b->critic_dim != first.critic_dim)
      throw std::invalid_argument("concat_batches: batches of different observation sizes");
    n += b->size();
    boots += static_cast<int>(b->bootstrap_obs.cols());
  }
  const bool critic = first.critic_obs.size() > 0;
  out.obs_dim = first.obs_dim;
  out.critic_dim = first.critic_dim;
  out.obs.resize(first.obs_dim, n);
  out.actions.resize(2, n);
  out.logp.resize(n);
  for (auto& r : out.rewards) r.resize(n);
  out.lcf.resize(n);
  out.position.resize(2, n);
  out.bootstrap_obs.resize(first.obs_dim, boots);
  if (critic) {
    out.critic_obs.resize(first.critic_dim, n);
    out.bootstrap_critic_obs.resize(first.critic_dim, boots);
  }
  out.step_of.reserve(n);
  out.agent_of.reserve(n);
  // Each part once into its place: no regrowing of the whole batch per part.
  int n0 = 0, b0 = 0;
  for (const Batch* b : parts) {
    const int k = b->size(), kb = static_cast<int>(b->bootstrap_obs.cols());
    if (k > 0) {
      out.obs.middleCols(n0, k) = b->obs;
      out.actions.middleCols(n0, k) = b->actions;
      out.logp.segment(n0, k) = b->logp;
      for (int s = 0; s < 3; ++s) out.rewards[s].segment(n0, k) = b->rewards[s];
      out.lcf.segment(n0, k) = b->lcf;
      out.position.middleCols(n0, k) = b->position;
      if (critic) out.critic_obs.middleCols(n0, k) = b->critic_obs;
    }
    if (kb > 0) {
      out.bootstrap_obs.middleCols(b0, kb) = b->bootstrap_obs;
      if (critic) out.bootstrap_critic_obs.middleCols(b0, kb) = b->bootstrap_critic_obs;
    }
    out.step_of.insert(out.step_of.end(), b->step_of.begin(), b->step_of.end());
    out.agent_of.insert(out.agent_of.end(), b->agent_of.begin(), b->agent_of.end());
    for (Segment seg : b->segments) {
      seg.start += n0;
      if (seg.bootstrap >= 0) seg.bootstrap += b0;
      out.segments.push_back(seg);
    }
    out.env_steps += b->env_steps;
    EpisodeMetrics& m = out.metrics;
    m.ended += b->metrics.ended;
    m.reward_sum += b->metrics.reward_sum;
    m.episodes += b->metrics.episodes;
    for (const auto& [source, tally] : b->metrics.ended_by_source)
      m.ended_by_source[source] += tally;
    n0 += k;
    b0 += kb;
  }
}

void append_batch(Batch& dst, const Batch& src) {
  if (dst.size() == 0 && dst.segments.empty()) {
    dst = src;
    return;
  }
  const Batch* parts[] = {&dst, &src};
  Batch out;
  concat_batches(parts, out);
  dst = std::move(out);
}

}  // namespace copo::learner
