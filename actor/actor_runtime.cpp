#include "actor/actor_runtime.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include "actor/link_watch.h"
#include "actor/run_endpoint.h"
#include "actor/sampler.h"
#include "actor/send_credit.h"
#include "actor/wire_format.h"
#include "common/logging.h"
#include "common/stop_signal.h"

namespace copo::learner {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

Actor::Actor(const ActorSettings& settings, const TrainConfig& config)
    : settings_(settings), config_(config), digest_(config_digest(config)) {
  // The digest is the config's as the learner computes it; the sampling layout may differ.
  if (settings_.scenes > 0) config_.num_envs = settings_.scenes;
  if (settings_.fragment_length > 0) config_.fragment_length = settings_.fragment_length;
}

ActorSummary Actor::run() {
  const ActorSettings& s = settings_;
  const TrainConfig& c = config_;
  const long c_batch = c.batch_env_steps();
  const int fragment_length = c.fragment_steps();
  Sampler sampler(c, s.actor_id);
  nn::Mlp<float> policy({sampler.obs_dim(), c.hidden, c.hidden, 4});
  LcfDistribution lcf;
  // Inference on one thread (Eigen's and oneDNN's OpenMP), leaving the other cores to the
  // learner and the other actors.
  Eigen::setNbThreads(1);
  nn::set_matmul_threads(1);
  // Listeners before the endpoint: they outlive its node.
  dds::QueueReader<wire::PolicyUpdate> policies(4);
  ActorSummary out;
  uint64_t& version = out.policy_version;
  uint64_t& sequence = out.fragments_sent;
  // A restarted actor is a new sender: its sequence numbers start again under a new incarnation.
  // So is one whose link the learner stopped hearing (actor/link_watch.h): its participant is
  // rebuilt, and what the old one had not delivered is left behind.
  std::unique_ptr<RunEndpoint> ep;
  eprosima::fastdds::dds::DataWriter* writer = nullptr;
  auto connect = [&] {
    writer = nullptr;
    ep.reset();  // the old participant first: its ports go before the new one opens its own
    out.incarnation = new_incarnation();
    sequence = 0;
    ep = std::make_unique<RunEndpoint>(s.dds, s.run_id, digest_, wire::ACTOR, s.actor_id,
                                       out.incarnation);
    ep->node().create_reader(ep->policy_topic(), dds::TopicKind::kLatest, &policies);
    writer = ep->node().create_writer(ep->fragment_topic(), dds::TopicKind::kStream);
    ep->heartbeat().set_policy_version(version);
  };
  connect();
  spdlog::info(
      "actor {} of run {} on domain {}: {} scene(s) in turn, fragments of {} env steps, waiting "
      "for the first policy",
      s.actor_id, s.run_id, ep->options().domain, sampler.num_envs(), fragment_length);

  bool have_policy = false, learner_up = false;
  actor::SendCredit credit(double(c_batch) / fragment_length, s.run_ahead);
  actor::LinkWatch link(s.link_timeout);
  // Heard: a learner reader matched, and every fragment written so far acknowledged. The watch
  // asks only while it is on and the learner up (asking takes the writer's lock).
  auto heard = [&] {
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    writer->get_publication_matched_status(st);
    return st.current_count > 0 && writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
                                       0, 0)) == ReturnCode_t::RETCODE_OK;
  };
  auto actors_alive = [&] { return ep->peers().alive(wire::ACTOR, std::chrono::seconds(3)); };
  auto may_send = [&] { return credit.may_send(actors_alive()); };
  auto reconnect = [&] {
    spdlog::warn(
        "actor {}: the learner is up but has not heard incarnation {:016x} for {:.0f} s ({} "
        "fragments sent, not all acknowledged); reconnecting as a new incarnation",
        s.actor_id, out.incarnation, link.timeout_s(), sequence);
    connect();
    link.reconnected(Clock::now());
    learner_up = false;
  };
  auto stopping = [&] { return stop_ || stop_requested(); };
  auto last_version_at = Clock::now();
  long bad_policies = 0, uneven_warnings = 0, env_steps = 0;
  double busy_s = 0;  // sampling time, for the heartbeat's busy fraction
  auto silent_since = Clock::now();
  const auto start = Clock::now();
  const auto silence = std::chrono::milliseconds(static_cast<long>(s.learner_silence * 1e3));
  Batch b;  // its buffers are kept from fragment to fragment
  while (!stopping()) {
    // Take the newest policy that has arrived; wait when there is nothing to sample with.
    const bool waiting = !have_policy || !learner_up || !may_send();
    for (auto u = policies.pop(waiting ? 200ms : 0ms); u; u = policies.pop(0ms)) {
      try {
        if (u->run_id() != s.run_id || u->config_digest() != digest_)
          throw WireError("policy update of another run or config");
        apply_policy_update(*u, policy, lcf);
      } catch (const WireError& e) {
        if (bad_policies++ < 5)
          spdlog::warn("actor {}: policy update ignored: {}", s.actor_id, e.what());
        continue;
      }
      // Synchronous: the learner says how many env steps each actor samples per version, in
      // fragments of the layout's length (shorter when the share is shorter), scenes in turn.
      int steps_now = fragment_length, fragments_now = 1;
      if (u->synchronous() && u->sync_steps() > 0) {
        const long share = static_cast<long>(u->sync_steps());
        steps_now = static_cast<int>(std::min<long>(fragment_length, share));
        fragments_now = static_cast<int>((share + steps_now - 1) / steps_now);
        if (share % steps_now != 0 && uneven_warnings++ < 5)
          spdlog::warn(
              "actor {}: a synchronous share of {} env steps is not a whole number of {}-step "
              "fragments; the batch will be larger",
              s.actor_id, share, steps_now);
      }
      if (steps_now != sampler.fragment_length()) sampler.set_fragment_length(steps_now);
      if (!have_policy || u->version() != version) {
        credit.on_version(u->version(), u->synchronous(), u->queued_fragments(), actors_alive(),
                          fragments_now);
        last_version_at = Clock::now();
      }
      version = u->version();
      have_policy = true;
      if (u->num_agents() > 0 && u->num_agents() != sampler.num_agents())
        sampler.set_num_agents(u->num_agents());
      ep->heartbeat().set_policy_version(version);
    }
    if (ep->peers().learner_finished()) {
      spdlog::info("actor {}: the learner finished the run", s.actor_id);
      break;
    }
    const bool up = ep->peers().alive(wire::LEARNER, silence) > 0;
    if (up != learner_up) {
      if (up)
        spdlog::info("actor {}: learner up (policy version {})", s.actor_id, version);
      else
        spdlog::info("actor {}: learner silent, pausing", s.actor_id);
      learner_up = up;
      silent_since = Clock::now();
    }
    if (link.deaf(Clock::now(), learner_up, heard)) {
      reconnect();
      continue;
    }
    if (!learner_up) {
      if (s.learner_timeout > 0 &&
          Clock::now() - silent_since > std::chrono::duration<double>(s.learner_timeout)) {
        spdlog::info("actor {}: no learner for {} s, stopping", s.actor_id, s.learner_timeout);
        break;
      }
      continue;
    }
    if (have_policy && !may_send() && Clock::now() - last_version_at > std::chrono::seconds(10)) {
      spdlog::info("actor {}: no new policy for 10 s at version {}; one more fragment", s.actor_id,
                   version);
      credit.on_stall();
      last_version_at = Clock::now();
    }
    if (!have_policy || !may_send()) continue;
    const auto sample_from = Clock::now();
    sampler.collect_fragment(policy, lcf, b);
    busy_s += std::chrono::duration<double>(Clock::now() - sample_from).count();
    ep->heartbeat().set_busy_fraction(busy_s /
                                      std::chrono::duration<double>(Clock::now() - start).count());
    wire::TrajectoryFragment f = to_fragment(
        b, {s.run_id, s.actor_id, sequence, version, c.scene.scene, digest_, out.incarnation});
    // Blocks while the DDS history is full of unacknowledged samples (a learner that is slow to
    // take them), not past a stop or its silence.
    bool deaf = false;
    const bool sent = dds::write_blocking(writer, &f, [&] {
      const bool up = ep->peers().alive(wire::LEARNER, silence) > 0;
      deaf = link.deaf(Clock::now(), up, heard);
      return !stopping() && up && !ep->peers().learner_finished() && !deaf;
    });
    if (deaf) {
      reconnect();
      continue;
    }
    if (sent) {
      ++sequence;
      credit.sent();
      env_steps += b.env_steps;
      const double rate = env_steps / std::chrono::duration<double>(Clock::now() - start).count();
      ep->heartbeat().update([&](wire::Heartbeat& h) {
        h.fragments_sent(sequence);
        h.env_steps(static_cast<uint64_t>(env_steps));
        h.env_steps_per_s(rate);
      });
    }
  }
  // Sent means delivered: wait (bounded) until the learner has acknowledged every fragment.
  out.all_acknowledged = writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0)) ==
                         ReturnCode_t::RETCODE_OK;
  return out;
}

}  // namespace copo::learner
