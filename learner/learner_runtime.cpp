#include "learner/learner_runtime.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "actor/run_endpoint.h"
#include "actor/wire_format.h"
#include "common/logging.h"
#include "common/stop_signal.h"
#include "learner/batch_assembler.h"
#include "learner/checkpoint.h"
#include "learner/copo_trainer.h"

namespace copo::learner {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

Learner::Learner(const LearnerSettings& settings, const TrainConfig& config, long max_env_steps)
    : settings_(settings), config_(config), digest_(config_digest(config)) {
  if (max_env_steps > 0) config_.max_env_steps = max_env_steps;
}

void Learner::run() {
  const LearnerSettings& s = settings_;
  const TrainConfig& c = config_;
  CopoTrainer trainer(c);
  if (!s.resume.empty()) {
    trainer.restore(read_checkpoint_file(s.resume));
    spdlog::info("resumed from {} at iteration {}, {} env steps", s.resume, trainer.iteration(),
                 trainer.env_steps());
  }
  RunOutput output(s.output, trainer);
  const bool synchronous = s.max_policy_lag == 0;
  // A batch is whole rounds of the sampling layout (actor/sampler.h).
  const long batch_steps = c.batch_env_steps();
  if (synchronous && batch_steps % s.sync_actors != 0)
    throw std::runtime_error("--sync-actors " + std::to_string(s.sync_actors) +
                             " does not divide the batch of " + std::to_string(batch_steps) +
                             " env steps");
  const auto actor_timeout = std::chrono::milliseconds(static_cast<long>(s.actor_timeout_s * 1e3));
  // Listeners before the endpoint: they outlive its node. Flow control is the actors' credit; a
  // queue that fills anyway (actors that ignore it) drops its oldest fragments, counted.
  dds::QueueReader<wire::TrajectoryFragment> inbox(64);
  RunEndpoint ep(s.dds, s.run_id, digest_, wire::LEARNER, 0, new_incarnation());
  ep.node().create_reader(ep.fragment_topic(), dds::TopicKind::kStream, &inbox);
  auto* policy_writer = ep.node().create_writer(ep.policy_topic(), dds::TopicKind::kLatest);
  PeerMonitor& peers = ep.peers();
  auto agents_now = [&] {
    return c.algorithm == Algorithm::kCl
               ? curriculum_agents(c.scene.num_agents, trainer.env_steps(), c.max_env_steps)
               : c.scene.num_agents;
  };
  auto publish = [&] {
    const int n = agents_now();
    const int stage = c.algorithm == Algorithm::kCl
                          ? static_cast<int>(std::lround(4.0 * n / c.scene.num_agents)) - 1
                          : -1;
    wire::PolicyUpdate u =
        to_policy_update(trainer.policy(), trainer.lcf(),
                         static_cast<uint64_t>(trainer.iteration()), s.run_id, stage, n, digest_);
    u.synchronous(synchronous);
    u.queued_fragments(static_cast<uint32_t>(inbox.size()));
    u.sync_steps(synchronous ? batch_steps / s.sync_actors : 0);
    dds::write_with_retry(policy_writer, &u);
    ep.heartbeat().set_policy_version(static_cast<uint64_t>(trainer.iteration()));
  };
  publish();
  auto stopping = [&] { return stop_ || stop_requested(); };
  spdlog::info("learner {} on domain {}: waiting for fragments ({} env steps per batch, {})",
               s.run_id, ep.options().domain, batch_steps,
               synchronous ? "synchronous"
                           : "asynchronous, max policy lag " + std::to_string(s.max_policy_lag));
  spdlog::info("learner matmuls: {} (precision setting '{}')", trainer.backend_description(),
               c.precision);
  GateSettings gs;
  gs.run_id = s.run_id;
  gs.config_digest = digest_;
  gs.obs_dim = trainer.inputs().obs_dim;
  gs.max_policy_lag = s.max_policy_lag;
  gs.synchronous = synchronous;
  gs.sync_actors = s.sync_actors;
  gs.sync_share = batch_steps / s.sync_actors;
  gs.max_transitions = s.max_transitions;
  BatchAssembler assembler(gs, batch_steps);
  Batch batch;
  auto last_wait_log = Clock::now();
  // The heartbeat's progress for copo_monitor: shares of the wall-clock since this process
  // started (idle: waiting for fragments; busy: the rest, as progress.csv's learner_busy_s), its
  // rate; the last iteration's success and LCF; the gate's rejects (Heartbeat.rejects holds 12).
  const auto run_from = Clock::now();
  const long steps_from = trainer.env_steps();
  double total_idle_s = 0, total_busy_s = 0;
  constexpr size_t kHeartbeatRejects = 12;
  auto report_progress = [&](double idle_now_s, const IterationStats* st) {
    const double wall_s =
        std::max(1e-9, std::chrono::duration<double>(Clock::now() - run_from).count());
    const std::set<long> alive = peers.alive_ids(wire::ACTOR, actor_timeout);
    ep.heartbeat().update([&](wire::Heartbeat& h) {
      h.env_steps(static_cast<uint64_t>(trainer.env_steps()));
      h.target_env_steps(static_cast<uint64_t>(c.max_env_steps));
      h.env_steps_per_s((trainer.env_steps() - steps_from) / wall_s);
      h.queued_fragments(static_cast<uint32_t>(inbox.size()));
      h.actors_alive(static_cast<uint32_t>(alive.size()));
      h.idle_fraction((total_idle_s + idle_now_s) / wall_s);
      h.busy_fraction(total_busy_s / wall_s);
      if (!st) return;
      h.success_rate(st->metrics.ended.rate(sim::Termination::kSuccess));
      h.lcf_mean_deg(st->lcf_mean_deg);
      h.lcf_std_deg(st->lcf_std_deg);
      h.rejected(static_cast<uint64_t>(assembler.rejected()));
      h.rejects(assembler.reject_counts(kHeartbeatRejects, alive));
    });
  };
  report_progress(0, nullptr);
  while (trainer.env_steps() < c.max_env_steps && !stopping()) {
    double idle_s = 0;
    const auto iteration_from = Clock::now();
    while (!assembler.full() && !stopping()) {
      for (const std::string& line : peers.changes(actor_timeout)) spdlog::info("{}", line);
      const auto wait_from = Clock::now();
      auto f = inbox.pop(200ms);
      idle_s += std::chrono::duration<double>(Clock::now() - wait_from).count();
      report_progress(idle_s, nullptr);
      if (f) {
        assembler.offer(*f, trainer.iteration());
      } else if (Clock::now() - last_wait_log > 10s) {
        spdlog::info("waiting for fragments ({} actors alive, {} rejected so far)",
                     peers.alive(wire::ACTOR, actor_timeout), assembler.rejected());
        last_wait_log = Clock::now();
      }
    }
    if (stopping()) {
      if (const long n = assembler.abandon(); n > 0)
        spdlog::info("{} fragments of an unfinished batch not trained on (stopped)", n);
      break;
    }
    ProgressExtras x;
    assembler.take(batch, &x.policy_lag);
    x.num_agents = agents_now();
    const long before = trainer.env_steps();
    const IterationStats st = trainer.train_on(batch);
    publish();
    x.fragments = assembler.trained();
    x.rejected = assembler.rejected();
    x.actors_alive = peers.alive(wire::ACTOR, actor_timeout);
    x.idle_s = idle_s;
    x.busy_s = std::chrono::duration<double>(Clock::now() - iteration_from).count() - idle_s;
    x.actor_busy_fraction = peers.actor_busy_fraction(actor_timeout);
    output.iteration(trainer, st, x, before);
    total_idle_s += idle_s;
    total_busy_s += std::chrono::duration<double>(Clock::now() - iteration_from).count() - idle_s;
    report_progress(0, &st);
  }
  output.final_checkpoint(trainer);
  // Tell the actors the run is over (they exit) rather than letting them think we crashed.
  ep.heartbeat().finish();
  // Fragments that arrived while the last update ran (acknowledged to their actors, so counted
  // as sent there) pass the gate too, for the per-sender accounting; they are not trained on.
  for (auto f = inbox.pop(0ms); f; f = inbox.pop(0ms)) assembler.drain(*f, trainer.iteration());
  for (const std::string& line : assembler.report(inbox.dropped(), inbox.size()))
    spdlog::info("{}", line);
  if (inbox.dropped() > 0)
    spdlog::warn("{} fragments dropped: the learner's queue was full", inbox.dropped());
  if (!assembler.accounting_adds_up()) spdlog::error("fragment accounting does not add up");
  if (peers.foreign() > 0) spdlog::info("{} heartbeats of other runs ignored", peers.foreign());
  spdlog::info("policy parameter digest {:016x}", parameter_digest(trainer.policy()));
  spdlog::info("learner done at {} env steps{}", trainer.env_steps(),
               stopping() ? " (stopped by signal)" : "");
}

}  // namespace copo::learner
