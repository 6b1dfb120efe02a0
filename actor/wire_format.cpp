#include "actor/wire_format.h"

#include <cmath>

#include "actor/experiment_config.h"
#include "common/framed_file.h"

namespace copo::learner {
namespace {

std::vector<float> column_block(const Mat<float>& m, int start, int count) {
  return std::vector<float>(m.data() + static_cast<size_t>(start) * m.rows(),
                            m.data() + static_cast<size_t>(start + count) * m.rows());
}

template <typename V>
std::vector<float> slice(const V& v, int start, int count) {
  return std::vector<float>(v.data() + start, v.data() + start + count);
}

void check_finite(const std::vector<float>& v, const std::string& what) {
  for (float x : v)
    if (!std::isfinite(x)) throw WireError(what + " contains NaN or Inf");
}

}  // namespace

uint64_t config_digest(const TrainConfig& c) {
  return copo::fnv1a64(to_proto(c).SerializeAsString());
}

wire::TrajectoryFragment to_fragment(const Batch& b, const FragmentHeader& h) {
  wire::TrajectoryFragment f;
  f.schema_version(wire::kSchemaVersion);
  f.run_id(h.run_id);
  f.actor_id(h.actor_id);
  f.sequence_number(h.sequence_number);
  f.policy_version(h.policy_version);
  f.config_digest(h.config_digest);
  f.incarnation(h.incarnation);
  f.scene(h.scene);
  f.obs_dim(b.obs_dim);
  const bool own_critic = b.critic_obs.size() == 0;
  f.critic_dim(own_critic ? 0 : b.critic_dim);
  f.env_steps(static_cast<uint32_t>(b.env_steps));
  for (const Segment& s : b.segments) {
    wire::AgentSegment a;
    a.agent_id(b.agent_of.empty() ? -1 : b.agent_of[s.start]);
    a.length(s.length);
    a.observations(column_block(b.obs, s.start, s.length));
    if (!own_critic) a.critic_inputs(column_block(b.critic_obs, s.start, s.length));
    a.actions(column_block(b.actions, s.start, s.length));
    a.behaviour_logp(slice(b.logp, s.start, s.length));
    a.reward_individual(slice(b.rewards[kIndividual], s.start, s.length));
    a.reward_neighbourhood(slice(b.rewards[kNeighbourhood], s.start, s.length));
    a.reward_global(slice(b.rewards[kGlobal], s.start, s.length));
    a.lcf(b.lcf(s.start));
    a.terminated(s.terminated);
    if (!s.terminated) {
      a.bootstrap_observation(column_block(b.bootstrap_obs, s.bootstrap, 1));
      if (!own_critic)
        a.bootstrap_critic_input(column_block(b.bootstrap_critic_obs, s.bootstrap, 1));
    }
    f.segments().push_back(std::move(a));
  }
  const EpisodeMetrics& m = b.metrics;
  wire::FragmentMetrics fm;
  using sim::Termination;
  fm.agents_ended(static_cast<uint32_t>(m.ended.total()));
  fm.successes(static_cast<uint32_t>(m.ended.count(Termination::kSuccess)));
  fm.crashes(static_cast<uint32_t>(m.ended.count(Termination::kCrash)));
  fm.out_of_road(static_cast<uint32_t>(m.ended.count(Termination::kOutOfRoad)));
  fm.max_step(static_cast<uint32_t>(m.ended.count(Termination::kMaxStep)));
  fm.reward_sum(m.reward_sum);
  fm.episodes(static_cast<uint32_t>(m.episodes));
  f.metrics(fm);
  return f;
}

Batch from_fragment(const wire::TrajectoryFragment& f) {
  const std::string where = "fragment " + std::to_string(f.sequence_number()) + " from actor " +
                            std::to_string(f.actor_id()) + ": ";
  if (f.schema_version() != wire::kSchemaVersion)
    throw WireError(where + "schema version " + std::to_string(f.schema_version()) + ", expected " +
                    std::to_string(wire::kSchemaVersion));
  const int d = static_cast<int>(f.obs_dim()), cd = static_cast<int>(f.critic_dim());
  if (d <= 0 || d > 4096) throw WireError(where + "obs_dim " + std::to_string(d) + " out of range");
  if (cd < 0 || cd > 65536) throw WireError(where + "critic_dim out of range");
  // Every segment is checked before anything is allocated, so what the batch allocates is
  // bounded by the values the sample actually carries, never by the lengths and dimensions it
  // claims (a short hostile sample could otherwise ask for gigabytes).
  long total = 0;
  int k = 0;
  for (const auto& s : f.segments()) {
    const std::string seg = where + "segment " + std::to_string(k++) + ": ";
    if (s.length() == 0 || s.length() > 100000)
      throw WireError(seg + "length " + std::to_string(s.length()) + " out of range");
    const size_t len = s.length();
    auto expect = [&](const std::vector<float>& v, size_t size, const char* name) {
      if (v.size() != size)
        throw WireError(seg + name + " has " + std::to_string(v.size()) + " values, expected " +
                        std::to_string(size));
      check_finite(v, seg + name);
    };
    expect(s.observations(), len * d, "observations");
    expect(s.actions(), len * 2, "actions");
    expect(s.behaviour_logp(), len, "behaviour_logp");
    expect(s.reward_individual(), len, "reward_individual");
    expect(s.reward_neighbourhood(), len, "reward_neighbourhood");
    expect(s.reward_global(), len, "reward_global");
    expect(s.critic_inputs(), cd > 0 ? len * cd : 0, "critic_inputs");
    if (!std::isfinite(s.lcf()) || std::abs(s.lcf()) > 1.0f)
      throw WireError(seg + "lcf outside [-1, 1]");
    expect(s.bootstrap_observation(), s.terminated() ? 0 : d, "bootstrap_observation");
    expect(s.bootstrap_critic_input(), (!s.terminated() && cd > 0) ? cd : 0,
           "bootstrap_critic_input");
    total += s.length();
  }
  if (total > 10000000)
    throw WireError(where + "too many transitions (" + std::to_string(total) + ")");
  Batch b;
  b.obs_dim = d;
  b.critic_dim = cd > 0 ? cd : d;
  b.env_steps = f.env_steps();
  const int n = static_cast<int>(total);
  b.obs.resize(d, n);
  b.actions.resize(2, n);
  b.logp.resize(n);
  for (auto& r : b.rewards) r.resize(n);
  b.lcf.resize(n);
  if (cd > 0) b.critic_obs.resize(cd, n);
  std::vector<float> boot, boot_critic;
  int at = 0;
  for (const auto& s : f.segments()) {
    const int len = static_cast<int>(s.length());
    std::copy(s.observations().begin(), s.observations().end(), b.obs.data() + size_t(at) * d);
    std::copy(s.actions().begin(), s.actions().end(), b.actions.data() + size_t(at) * 2);
    if (cd > 0)
      std::copy(s.critic_inputs().begin(), s.critic_inputs().end(),
                b.critic_obs.data() + size_t(at) * cd);
    for (int i = 0; i < len; ++i) {
      b.logp(at + i) = s.behaviour_logp()[i];
      b.rewards[kIndividual](at + i) = s.reward_individual()[i];
      b.rewards[kNeighbourhood](at + i) = s.reward_neighbourhood()[i];
      b.rewards[kGlobal](at + i) = s.reward_global()[i];
      b.lcf(at + i) = s.lcf();
      b.agent_of.push_back(s.agent_id());
      b.step_of.push_back(-1);
    }
    Segment out{at, len, s.terminated(), -1};
    if (!s.terminated()) {
      out.bootstrap = static_cast<int>(boot.size() / d);
      boot.insert(boot.end(), s.bootstrap_observation().begin(), s.bootstrap_observation().end());
      boot_critic.insert(boot_critic.end(), s.bootstrap_critic_input().begin(),
                         s.bootstrap_critic_input().end());
    }
    b.segments.push_back(out);
    at += len;
  }
  b.bootstrap_obs = Eigen::Map<Mat<float>>(boot.data(), d, static_cast<int>(boot.size() / d));
  if (cd > 0)
    b.bootstrap_critic_obs =
        Eigen::Map<Mat<float>>(boot_critic.data(), cd, static_cast<int>(boot_critic.size() / cd));
  b.position = Mat<float>::Zero(2, n);
  const auto& m = f.metrics();
  b.metrics.ended.add(sim::Termination::kSuccess, m.successes());
  b.metrics.ended.add(sim::Termination::kCrash, m.crashes());
  b.metrics.ended.add(sim::Termination::kOutOfRoad, m.out_of_road());
  b.metrics.ended.add(sim::Termination::kMaxStep, m.max_step());
  // agents_ended is redundant on the wire: a sample whose parts disagree is malformed.
  if (b.metrics.ended.total() != static_cast<long>(m.agents_ended()))
    throw WireError(where + "metrics.agents_ended " + std::to_string(m.agents_ended()) +
                    " is not the sum of the terminations (" +
                    std::to_string(b.metrics.ended.total()) + ")");
  b.metrics.reward_sum = m.reward_sum();
  b.metrics.episodes = m.episodes();
  b.metrics.ended_by_source = {{f.actor_id(), b.metrics.ended}};
  return b;
}

wire::PolicyUpdate to_policy_update(const nn::Mlp<float>& policy, const LcfDistribution& lcf,
                                    uint64_t version, const std::string& run_id,
                                    int curriculum_stage, int num_agents, uint64_t digest) {
  wire::PolicyUpdate u;
  u.schema_version(wire::kSchemaVersion);
  u.run_id(run_id);
  u.version(version);
  const std::vector<std::string> names = policy.param_names();
  for (int k = 0; k < policy.num_layers(); ++k) {
    wire::LayerShape w, bias;
    w.name("policy." + names[2 * k]);
    w.rows(static_cast<uint32_t>(policy.weight(k).rows()));
    w.cols(static_cast<uint32_t>(policy.weight(k).cols()));
    bias.name("policy." + names[2 * k + 1]);
    bias.rows(static_cast<uint32_t>(policy.bias(k).size()));
    bias.cols(1);
    u.shapes().push_back(w);
    u.shapes().push_back(bias);
  }
  u.policy_weights(std::vector<float>(policy.params().begin(), policy.params().end()));
  u.lcf_mean(lcf.mean());
  u.lcf_std(lcf.stddev());
  u.curriculum_stage(curriculum_stage);
  u.num_agents(num_agents);
  u.config_digest(digest);
  return u;
}

void apply_policy_update(const wire::PolicyUpdate& u, nn::Mlp<float>& policy,
                         LcfDistribution& lcf) {
  const std::string where = "policy update " + std::to_string(u.version()) + ": ";
  if (u.schema_version() != wire::kSchemaVersion)
    throw WireError(where + "schema version mismatch");
  if (static_cast<int>(u.shapes().size()) != 2 * policy.num_layers())
    throw WireError(where + std::to_string(u.shapes().size()) + " layer shapes, expected " +
                    std::to_string(2 * policy.num_layers()));
  for (int k = 0; k < policy.num_layers(); ++k) {
    const auto& w = u.shapes()[2 * k];
    const auto& b = u.shapes()[2 * k + 1];
    if (w.rows() != policy.weight(k).rows() || w.cols() != policy.weight(k).cols() ||
        b.rows() != policy.bias(k).size() || b.cols() != 1)
      throw WireError(where + "layer " + std::to_string(k) + " shape differs from this network's");
  }
  if (u.policy_weights().size() != policy.num_params())
    throw WireError(where + std::to_string(u.policy_weights().size()) + " weights, expected " +
                    std::to_string(policy.num_params()));
  check_finite(u.policy_weights(), where + "policy_weights");
  if (!std::isfinite(u.lcf_mean()) || std::abs(u.lcf_mean()) >= 1.0 ||
      !std::isfinite(u.lcf_std()) || u.lcf_std() <= 0)
    throw WireError(where + "LCF parameters out of range");
  std::copy(u.policy_weights().begin(), u.policy_weights().end(), policy.params().begin());
  lcf.p = std::atanh(u.lcf_mean());
  lcf.q = std::log(u.lcf_std());
}

}  // namespace copo::learner
