// copo_learner: the distributed learner. Publishes the policy, receives trajectory fragments from
// the actors over Fast DDS, validates each one (run id, config digest, policy lag, sizes, finite
// numbers) and counts rejects by reason, trains on every batch of env steps and
// publishes the new policy; writes progress.csv and checkpoints like copo_train. With
// --max-policy-lag 0 it is the synchronous on-policy trainer of the paper: only fragments of the
// current policy are accepted and they are trained on in actor order, so a run is reproducible
// from its seed (and equals copo_train when one actor samples the whole batch).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <tuple>

#include "common/dds/dds_flags.h"
#include "common/dds/topics.h"
#include "common/logging.h"
#include "common/stop_signal.h"
#include "idl/copoPubSubTypes.h"
#include "learner/checkpoint.h"
#include "learner/copo_trainer.h"
#include "learner/experiment_config.h"
#include "learner/fragment_gate.h"
#include "learner/gemm_threads.h"
#include "learner/heartbeat.h"
#include "learner/progress_log.h"
#include "learner/snapshots.h"
#include "learner/wire_format.h"

namespace {

struct ActorAccount {
  long trained = 0, rejected = 0;
};

struct Part {
  long actor = 0;
  uint64_t sequence = 0;
  copo::learner::Batch batch;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace std::chrono_literals;
  CLI::App app{"Distributed learner: trains on fragments from copo_actor processes"};
  std::string config_path, run_dir = "runs/learner", run_id = "run", log_level, resume_path;
  int max_policy_lag = 4, checkpoint_every = 10, sync_actors = 1, threads = 0;
  copo::learner::SnapshotSchedule snapshots;
  double actor_timeout_s = 3.0;
  long steps = -1, max_transitions = 200000;
  copo::dds::DdsFlags dds;
  app.add_option("--config", config_path, "experiment config (deploy/configs/*.pbtxt)")->required();
  app.add_option("--snapshot-every", snapshots.every,
                 "also keep a copy of the checkpoint every this many env steps, in "
                 "RUN_DIR/snapshots/ (0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--run-dir", run_dir, "progress.csv, checkpoint.bin and the log go here");
  app.add_option("--run-id", run_id, "DDS partition: actors of the same run id only");
  app.add_option("--max-policy-lag", max_policy_lag,
                 "oldest accepted policy version behind the current; 0 = synchronous")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--sync-actors", sync_actors,
                 "synchronous mode: actors 0..N-1 each sample batch / N env steps per version")
      ->check(CLI::Range(1, 1024));
  app.add_option("--steps", steps, "env steps to train for (default: the config's)");
  app.add_option("--resume", resume_path, "checkpoint to continue from");
  app.add_option("--checkpoint-every", checkpoint_every, "iterations between checkpoints")
      ->check(CLI::PositiveNumber);
  app.add_option("--actor-timeout", actor_timeout_s, "seconds without a heartbeat: actor gone")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-fragment-transitions", max_transitions,
                 "larger fragments are refused as oversized")
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", threads,
                 "GEMM threads of the update (default: OMP_NUM_THREADS, else the cores); a "
                 "synchronous run is bit-reproducible for the same seed and thread count")
      ->check(CLI::Range(1, 256));
  app.add_option("--log-level", log_level, "log level");
  copo::dds::add_dds_flags(app, dds);
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
    const int gemm_threads = copo::learner::use_gemm_threads(threads);
    const copo::dds::DdsOptions dds_options = copo::dds::resolve_dds_flags(dds, "learner");
    copo::learner::TrainConfig c = copo::learner::load_experiment_file(config_path);
    // The digest is of the config file as the actors read it (before this process's overrides).
    const uint64_t digest = copo::learner::config_digest(c);
    if (steps > 0) c.max_env_steps = steps;
    copo::learner::CopoTrainer trainer(c);
    if (!resume_path.empty()) {
      trainer.restore(copo::learner::read_checkpoint_file(resume_path));
      spdlog::info("resumed from {} at iteration {}, {} env steps", resume_path,
                   trainer.iteration(), trainer.env_steps());
    }
    std::filesystem::create_directories(run_dir);
    copo::learner::ProgressLog progress(run_dir + "/progress.csv", !resume_path.empty());
    const std::string ckpt_path = run_dir + "/checkpoint.bin";
    const bool synchronous = max_policy_lag == 0;
    // A batch is whole rounds of the sampling layout (learner/sampler.h).
    const long batch_steps = c.batch_env_steps();
    if (synchronous && batch_steps % sync_actors != 0)
      throw std::runtime_error("--sync-actors " + std::to_string(sync_actors) +
                               " does not divide the batch of " + std::to_string(batch_steps) +
                               " env steps of " + config_path);
    const auto actor_timeout = std::chrono::milliseconds(static_cast<long>(actor_timeout_s * 1e3));

    copo::dds::DdsOptions o = dds_options;
    o.partition = run_id;
    // Listeners must outlive the participant (declared first, destroyed last): the transport
    // thread may still deliver samples while the node shuts down.
    // Flow control is the actors' credit; a queue that fills anyway (actors that ignore it)
    // drops its oldest fragments, counted and reported.
    copo::dds::QueueReader<copo::wire::TrajectoryFragment> inbox(64);
    copo::learner::PeerMonitor peers(run_id, digest);
    copo::dds::DdsNode node(o);
    using eprosima::fastdds::dds::TypeSupport;
    node.create_reader(node.topic(copo::dds::kFragmentTopic,
                                  TypeSupport(new copo::wire::TrajectoryFragmentPubSubType())),
                       copo::dds::TopicKind::kStream, &inbox);
    auto* policy_writer = node.create_writer(
        node.topic(copo::dds::kPolicyTopic, TypeSupport(new copo::wire::PolicyUpdatePubSubType())),
        copo::dds::TopicKind::kLatest);
    auto* heartbeat_topic =
        node.topic(copo::dds::kHeartbeatTopic, TypeSupport(new copo::wire::HeartbeatPubSubType()));
    node.create_reader(heartbeat_topic, copo::dds::TopicKind::kStatus, &peers);
    copo::wire::Heartbeat me;
    me.run_id(run_id);
    me.role(copo::wire::LEARNER);
    me.id(0);
    me.config_digest(digest);
    copo::learner::HeartbeatPublisher heartbeat(
        node.create_writer(heartbeat_topic, copo::dds::TopicKind::kStatus), me);

    auto agents_now = [&] {
      return c.algorithm == copo::learner::Algorithm::kCl
                 ? copo::learner::curriculum_agents(c.scene.num_agents, trainer.env_steps(),
                                                    c.max_env_steps)
                 : c.scene.num_agents;
    };
    auto publish = [&] {
      const int n = agents_now();
      const int stage = c.algorithm == copo::learner::Algorithm::kCl
                            ? static_cast<int>(std::lround(4.0 * n / c.scene.num_agents)) - 1
                            : -1;
      copo::wire::PolicyUpdate u = copo::learner::to_policy_update(
          trainer.policy(), trainer.lcf(), static_cast<uint64_t>(trainer.iteration()), run_id,
          stage, n, digest);
      u.synchronous(synchronous);
      u.queued_fragments(static_cast<uint32_t>(inbox.size()));
      u.sync_steps(synchronous ? batch_steps / sync_actors : 0);
      copo::dds::write_with_retry(policy_writer, &u);
      heartbeat.set_policy_version(static_cast<uint64_t>(trainer.iteration()));
    };
    publish();
    copo::install_stop_handlers();
    spdlog::info(
        "learner {} on domain {}: waiting for fragments ({} env steps per batch, {}, {} GEMM "
        "threads)",
        run_id, o.domain, batch_steps,
        synchronous ? "synchronous"
                    : "asynchronous, max policy lag " + std::to_string(max_policy_lag),
        gemm_threads);
    spdlog::info("learner matmuls: {} (precision setting '{}')", trainer.backend_description(),
                 c.precision);
    copo::learner::GateSettings gs;
    gs.run_id = run_id;
    gs.config_digest = digest;
    gs.obs_dim = trainer.collector().obs_dim();
    gs.max_policy_lag = max_policy_lag;
    gs.synchronous = synchronous;
    gs.sync_actors = sync_actors;
    gs.sync_share = batch_steps / sync_actors;
    gs.max_transitions = max_transitions;
    copo::learner::FragmentGate gate(gs);
    std::map<long, ActorAccount> accounts;  // bounded: a flood of made-up actor ids is not kept
    auto account = [&](long actor) -> ActorAccount* {
      if (accounts.size() >= 4096 && !accounts.count(actor)) return nullptr;
      return &accounts[actor];
    };
    long fragments = 0, received = 0, unfinished = 0;
    const auto start = std::chrono::steady_clock::now();
    const long start_steps = trainer.env_steps();
    auto last_wait_log = start;
    while (trainer.env_steps() < c.max_env_steps && !copo::stop_requested()) {
      std::vector<Part> parts;
      std::map<long, long> steps_by_actor;  // env steps per actor in this batch
      long part_steps = 0;
      double lag_sum = 0, idle_s = 0;
      const auto iteration_from = std::chrono::steady_clock::now();
      while (part_steps < batch_steps && !copo::stop_requested()) {
        for (const std::string& line : peers.changes(actor_timeout)) spdlog::info("{}", line);
        const auto wait_from = std::chrono::steady_clock::now();
        auto f = inbox.pop(200ms);
        idle_s +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wait_from).count();
        if (!f) {
          if (std::chrono::steady_clock::now() - last_wait_log > 10s) {
            spdlog::info("waiting for fragments ({} actors alive, {} rejected so far)",
                         peers.alive(copo::wire::ACTOR, actor_timeout), gate.total_rejected());
            last_wait_log = std::chrono::steady_clock::now();
          }
          continue;
        }
        ++received;
        const long actor = f->actor_id();
        const long current = trainer.iteration();
        Part p;
        const std::string reason = gate.check(*f, current, steps_by_actor, &p.batch);
        if (!reason.empty()) {
          gate.reject(reason, *f);
          if (auto* a = account(actor)) ++a->rejected;
          continue;
        }
        p.actor = actor;
        p.sequence = f->sequence_number();
        steps_by_actor[actor] += p.batch.env_steps;
        const long version = static_cast<long>(f->policy_version());
        part_steps += p.batch.env_steps;
        lag_sum += current - version;
        parts.push_back(std::move(p));
      }
      if (copo::stop_requested()) {
        unfinished = static_cast<long>(parts.size());
        if (!parts.empty())
          spdlog::info("{} fragments of an unfinished batch not trained on (stopped)",
                       parts.size());
        break;
      }
      // Synchronous: a fixed order, so that the batch does not depend on arrival times.
      if (synchronous)
        std::sort(parts.begin(), parts.end(), [](const Part& a, const Part& b) {
          return std::tie(a.actor, a.sequence) < std::tie(b.actor, b.sequence);
        });
      copo::learner::Batch acc;
      std::vector<const copo::learner::Batch*> batch_parts;
      for (const Part& p : parts) {
        batch_parts.push_back(&p.batch);
        if (auto* a = account(p.actor)) ++a->trained;
      }
      copo::learner::concat_batches(batch_parts, acc);
      fragments += static_cast<long>(parts.size());
      const int batch_agents = agents_now();
      const long before = trainer.env_steps();
      const copo::learner::IterationStats s = trainer.train_on(acc);
      publish();
      copo::learner::ProgressExtras x;
      x.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      x.env_steps_per_s = (s.env_steps - start_steps) / x.elapsed_s;
      x.max_env_steps = c.max_env_steps;
      x.num_agents = batch_agents;
      x.fragments = fragments;
      x.rejected = gate.total_rejected();
      x.actors_alive = peers.alive(copo::wire::ACTOR, actor_timeout);
      x.policy_lag = parts.empty() ? 0.0 : lag_sum / parts.size();
      x.idle_s = idle_s;
      x.busy_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - iteration_from).count() -
          idle_s;
      x.actor_busy_fraction = peers.actor_busy_fraction(actor_timeout);
      progress.row(s, x);
      std::printf("%s\n", copo::learner::progress_line(s, x, true).c_str());
      std::fflush(stdout);
      if (s.iteration % checkpoint_every == 0)
        copo::learner::write_checkpoint_file(ckpt_path, trainer.checkpoint());
      copo::learner::write_snapshot_if_due(snapshots, run_dir, before, trainer);
    }
    copo::learner::write_checkpoint_file(ckpt_path, trainer.checkpoint());
    spdlog::info("checkpoint written: {} (iteration {}, {} env steps)", ckpt_path,
                 trainer.iteration(), trainer.env_steps());
    // Tell the actors the run is over (they exit) rather than letting them think we crashed.
    heartbeat.finish();
    // Fragments that arrived while the last update ran (acknowledged to their actors, so counted
    // as sent there) pass the gate too, for the per-sender accounting; they are not trained on.
    for (auto f = inbox.pop(0ms); f; f = inbox.pop(0ms)) {
      ++received;
      copo::learner::Batch ignored;
      const std::string reason = gate.check(*f, trainer.iteration(), {}, &ignored);
      if (!reason.empty())
        gate.reject(reason, *f);
      else
        ++unfinished;
    }
    for (const auto& [k, v] : gate.rejected()) spdlog::info("rejected {} fragments: {}", v, k);
    for (const auto& [actor, a] : accounts)
      spdlog::info("actor {}: {} fragments trained on, {} rejected", actor, a.trained, a.rejected);
    if (inbox.dropped() > 0)
      spdlog::warn("{} fragments dropped: the learner's queue was full", inbox.dropped());
    // Every fragment that reached this process, accounted for (tests/churn_test.sh checks it).
    spdlog::info(
        "fragment accounting: {} received = {} trained on + {} rejected + {} in an unfinished "
        "batch or queued at the end; besides, {} dropped (queue full) and {} still queued",
        received, fragments, gate.total_rejected(), unfinished, inbox.dropped(), inbox.size());
    if (received != fragments + gate.total_rejected() + unfinished)
      spdlog::error("fragment accounting does not add up");
    int shown = 0;
    for (const auto& [sender, st] : gate.senders())
      if (++shown <= 64)
        spdlog::info("actor {} incarnation {:016x}: {} fragments received, {} sequence gaps",
                     sender.first, sender.second, st.received, st.gaps);
    if (shown > 64) spdlog::info("... and {} more senders", shown - 64);
    spdlog::info("{} sequence gaps in all", gate.sequence_gaps());
    if (peers.foreign() > 0) spdlog::info("{} heartbeats of other runs ignored", peers.foreign());
    spdlog::info("policy parameter digest {:016x}",
                 copo::learner::parameter_digest(trainer.policy()));
    spdlog::info("learner done at {} env steps{}", trainer.env_steps(),
                 copo::stop_requested() ? " (stopped by signal)" : "");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_learner: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
