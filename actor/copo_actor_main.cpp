// copo_actor: steps one or more scenes with the latest policy it received over Fast DDS and
// publishes trajectory fragments of `--fragment-length` env steps. Asynchronous by default: it
// keeps sampling while the learner trains (behaviour log-probs travel with the data). When the
// learner runs synchronously (max_policy_lag 0) it samples exactly one fragment per policy
// version. It pauses while the learner is silent (a restarted learner is picked up), exits when
// the learner announces the end of the run, on SIGINT / SIGTERM, or after --learner-timeout.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "actor/send_credit.h"
#include "common/dds/dds_flags.h"
#include "common/dds/topics.h"
#include "common/logging.h"
#include "common/stop_signal.h"
#include "idl/copoPubSubTypes.h"
#include "learner/experiment_config.h"
#include "learner/heartbeat.h"
#include "learner/sampler.h"
#include "learner/wire_format.h"

int main(int argc, char** argv) {
  using namespace std::chrono_literals;
  using Clock = std::chrono::steady_clock;
  CLI::App app{"Simulator actor: samples fragments for copo_learner"};
  std::string config_path, run_id = "run", log_level;
  int actor_id = 0, fragment_length = 0, scenes = 0;
  double run_ahead = 2.0;
  double learner_timeout = 0, learner_silence = 3.0;
  copo::dds::DdsFlags dds;
  app.add_option("--config", config_path, "experiment config (the learner's)")->required();
  app.add_option("--actor-id", actor_id, "this actor's id (also selects its seeds)")
      ->check(CLI::Range(0, 1 << 20));
  app.add_option("--run-id", run_id, "DDS partition of the run");
  app.add_option("--fragment-length", fragment_length,
                 "env steps per fragment (default: the config's fragment_length)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--scenes", scenes,
                 "scenes stepped by this actor, in turn (default: the config's num_envs)")
      ->check(CLI::Range(0, 64));
  app.add_option("--learner-timeout", learner_timeout,
                 "exit after this many seconds without a learner (0: wait for one forever)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--learner-silence", learner_silence,
                 "seconds without a learner heartbeat before pausing")
      ->check(CLI::PositiveNumber);
  app.add_option("--run-ahead", run_ahead,
                 "asynchronous mode: how many batches (this actor's share of them) it may be "
                 "ahead of the learner; bounds staleness and leaves the CPU to the learner "
                 "(0: no bound)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", log_level, "log level");
  copo::dds::add_dds_flags(app, dds);
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
    copo::dds::DdsOptions o = copo::dds::resolve_dds_flags(dds, "actor");
    o.partition = run_id;
    copo::learner::TrainConfig c = copo::learner::load_experiment_file(config_path);
    const uint64_t digest = copo::learner::config_digest(c);  // as the learner computes it
    // The config's sampling layout unless the flags change it (learner/sampler.h).
    if (scenes > 0) c.num_envs = scenes;
    if (fragment_length > 0) c.fragment_length = fragment_length;
    const long c_batch = c.batch_env_steps();
    fragment_length = c.fragment_steps();
    copo::learner::Sampler sampler(c, actor_id);
    copo::nn::Mlp<float> policy({sampler.obs_dim(), c.hidden, c.hidden, 4});
    copo::learner::LcfDistribution lcf;
    // Inference on one thread (Eigen's and oneDNN's OpenMP), leaving the other cores to the
    // learner and the other actors.
    Eigen::setNbThreads(1);
    copo::nn::set_matmul_threads(1);

    // The listeners outlive the participant (see copo_learner).
    copo::dds::QueueReader<copo::wire::PolicyUpdate> policies(4);
    copo::learner::PeerMonitor peers(run_id, digest);
    copo::dds::DdsNode node(o);
    using eprosima::fastdds::dds::TypeSupport;
    node.create_reader(
        node.topic(copo::dds::kPolicyTopic, TypeSupport(new copo::wire::PolicyUpdatePubSubType())),
        copo::dds::TopicKind::kLatest, &policies);
    auto* writer =
        node.create_writer(node.topic(copo::dds::kFragmentTopic,
                                      TypeSupport(new copo::wire::TrajectoryFragmentPubSubType())),
                           copo::dds::TopicKind::kStream);
    auto* heartbeat_topic =
        node.topic(copo::dds::kHeartbeatTopic, TypeSupport(new copo::wire::HeartbeatPubSubType()));
    node.create_reader(heartbeat_topic, copo::dds::TopicKind::kStatus, &peers);
    copo::wire::Heartbeat me;
    me.run_id(run_id);
    me.role(copo::wire::ACTOR);
    me.id(actor_id);
    me.config_digest(digest);
    copo::learner::HeartbeatPublisher heartbeat(
        node.create_writer(heartbeat_topic, copo::dds::TopicKind::kStatus), me);
    copo::install_stop_handlers();
    spdlog::info(
        "actor {} of run {} on domain {}: {} scene(s) in turn, fragments of {} env steps, waiting "
        "for the first policy",
        actor_id, run_id, o.domain, sampler.num_envs(), fragment_length);

    uint64_t version = 0, sequence = 0;
    // A restarted actor is a new sender: its sequence numbers start again under a new incarnation.
    const uint64_t incarnation =
        (uint64_t(std::random_device{}()) << 32) ^ std::random_device{}() ^ uint64_t(::getpid());
    bool have_policy = false, learner_up = false;
    // Flow control (actor/send_credit.h).
    copo::actor::SendCredit credit(double(c_batch) / fragment_length, run_ahead);
    auto actors_alive = [&] { return peers.alive(copo::wire::ACTOR, std::chrono::seconds(3)); };
    auto may_send = [&] { return credit.may_send(actors_alive()); };
    auto last_version_at = Clock::now();
    long bad_policies = 0, uneven_warnings = 0, env_steps = 0;
    double busy_s = 0;  // sampling time, for the heartbeat's busy fraction
    auto silent_since = Clock::now();
    const auto start = Clock::now();
    const auto silence = std::chrono::milliseconds(static_cast<long>(learner_silence * 1e3));
    while (!copo::stop_requested()) {
      // Take the newest policy that has arrived; wait when there is nothing to sample with.
      const bool waiting = !have_policy || !learner_up || !may_send();
      for (auto u = policies.pop(waiting ? 200ms : 0ms); u; u = policies.pop(0ms)) {
        try {
          if (u->run_id() != run_id || u->config_digest() != digest)
            throw copo::learner::WireError("policy update of another run or config");
          copo::learner::apply_policy_update(*u, policy, lcf);
        } catch (const copo::learner::WireError& e) {
          if (bad_policies++ < 5)
            spdlog::warn("actor {}: policy update ignored: {}", actor_id, e.what());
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
                "actor {}: a synchronous share of {} env steps is not a whole number "
                "of {}-step fragments; the batch will be larger",
                actor_id, share, steps_now);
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
        heartbeat.set_policy_version(version);
      }
      if (peers.learner_finished()) {
        spdlog::info("actor {}: the learner finished the run", actor_id);
        break;
      }
      const bool up = peers.alive(copo::wire::LEARNER, silence) > 0;
      if (up != learner_up) {
        if (up)
          spdlog::info("actor {}: learner up (policy version {})", actor_id, version);
        else
          spdlog::info("actor {}: learner silent, pausing", actor_id);
        learner_up = up;
        silent_since = Clock::now();
      }
      if (!learner_up) {
        if (learner_timeout > 0 &&
            Clock::now() - silent_since > std::chrono::duration<double>(learner_timeout)) {
          spdlog::info("actor {}: no learner for {} s, stopping", actor_id, learner_timeout);
          break;
        }
        continue;
      }
      if (have_policy && !may_send() && Clock::now() - last_version_at > std::chrono::seconds(10)) {
        spdlog::info("actor {}: no new policy for 10 s at version {}; one more fragment", actor_id,
                     version);
        credit.on_stall();
        last_version_at = Clock::now();
      }
      if (!have_policy || !may_send()) continue;
      copo::learner::Batch b;
      const auto sample_from = Clock::now();
      sampler.collect_fragment(policy, lcf, b);
      busy_s += std::chrono::duration<double>(Clock::now() - sample_from).count();
      heartbeat.set_busy_fraction(busy_s /
                                  std::chrono::duration<double>(Clock::now() - start).count());
      copo::wire::TrajectoryFragment f = copo::learner::to_fragment(
          b, {run_id, actor_id, sequence, version, c.scene.scene, digest, incarnation});
      // Blocks while the DDS history is full of unacknowledged samples (a learner that is slow to
      // take them), not past a stop or its silence.
      const bool sent = copo::dds::write_blocking(writer, &f, [&] {
        return !copo::stop_requested() && peers.alive(copo::wire::LEARNER, silence) > 0 &&
               !peers.learner_finished();
      });
      if (sent) {
        ++sequence;
        credit.sent();
        env_steps += b.env_steps;
        heartbeat.set_fragments_sent(sequence);
        heartbeat.set_env_steps_per_s(env_steps /
                                      std::chrono::duration<double>(Clock::now() - start).count());
      }
    }
    // Sent means delivered: wait (bounded) until the learner has acknowledged every fragment.
    const bool acked = writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0)) ==
                       ReturnCode_t::RETCODE_OK;
    spdlog::info("actor {} incarnation {:016x} sent {} fragments ({}), last policy version {}",
                 actor_id, incarnation, sequence,
                 acked ? "all acknowledged" : "not all acknowledged", version);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_actor: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
