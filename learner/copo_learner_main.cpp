// copo_learner: the distributed learner. Publishes the policy, receives trajectory fragments from
// the actors over Fast DDS, validates each one (sizes, finite numbers, run id, policy lag) and
// counts rejects by reason, trains on every env_steps_per_batch env steps and publishes the new
// policy; writes progress.csv and checkpoints like copo_train.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "common/dds/dds_node.h"
#include "common/dds/topics.h"
#include "common/logging.h"
#include "common/stop_signal.h"
#include "idl/copoPubSubTypes.h"
#include "learner/checkpoint.h"
#include "learner/copo_trainer.h"
#include "learner/experiment_config.h"
#include "learner/wire_format.h"

int main(int argc, char** argv) {
  using namespace std::chrono_literals;
  CLI::App app{"Distributed learner: trains on fragments from copo_actor processes"};
  std::string config_path, run_dir = "runs/learner", run_id = "run", log_level, resume_path;
  int domain = 0, max_policy_lag = 4;
  long steps = -1;
  app.add_option("--config", config_path, "experiment config (deploy/configs/*.pbtxt)")->required();
  app.add_option("--run-dir", run_dir, "progress.csv and checkpoint.bin go here");
  app.add_option("--run-id", run_id, "DDS partition: actors of the same run id only");
  app.add_option("--domain", domain, "DDS domain (0..101)")->check(CLI::Range(0, 101));
  app.add_option("--max-policy-lag", max_policy_lag,
                 "oldest accepted policy version behind the current");
  app.add_option("--steps", steps, "env steps to train for (default: the config's)");
  app.add_option("--resume", resume_path, "checkpoint to continue from");
  app.add_option("--log-level", log_level, "log level");
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
    copo::learner::TrainConfig c = copo::learner::load_experiment_file(config_path);
    // The digest is of the config file as the actors read it (before this process's overrides).
    const uint64_t digest = copo::learner::config_digest(c);
    if (steps > 0) c.max_env_steps = steps;
    copo::learner::CopoTrainer trainer(c);
    if (!resume_path.empty()) trainer.restore(copo::learner::read_checkpoint_file(resume_path));
    std::filesystem::create_directories(run_dir);
    std::ofstream csv(run_dir + "/progress.csv");
    csv << "iteration,env_steps,agent_steps,agents_ended,success_rate,crash_rate,out_of_road_rate,"
           "lcf_mean_deg,"
           "kl,env_steps_per_s,fragments,rejected,elapsed_s\n";

    copo::dds::DdsOptions o;
    o.domain = domain;
    o.partition = run_id;
    // The listener must outlive the participant (declared first, destroyed last): the transport
    // thread may still deliver samples while the node shuts down.
    copo::dds::QueueReader<copo::wire::TrajectoryFragment> inbox(256);
    copo::dds::DdsNode node(o);
    using eprosima::fastdds::dds::TypeSupport;
    node.create_reader(node.topic(copo::dds::kFragmentTopic,
                                  TypeSupport(new copo::wire::TrajectoryFragmentPubSubType())),
                       copo::dds::TopicKind::kStream, &inbox);
    auto* policy_writer = node.create_writer(
        node.topic(copo::dds::kPolicyTopic, TypeSupport(new copo::wire::PolicyUpdatePubSubType())),
        copo::dds::TopicKind::kLatest);
    auto publish = [&] {
      copo::wire::PolicyUpdate u = copo::learner::to_policy_update(
          trainer.policy(), trainer.lcf(), static_cast<uint64_t>(trainer.iteration()), run_id, -1,
          trainer.config().scene.num_agents, digest);
      copo::dds::write_with_retry(policy_writer, &u);
    };
    publish();
    copo::install_stop_handlers();
    spdlog::info("learner {} on domain {}: waiting for fragments ({} env steps per batch)", run_id,
                 domain, c.env_steps_per_batch);
    std::map<std::string, long> rejected;
    long fragments = 0;
    const auto start = std::chrono::steady_clock::now();
    const long start_steps = trainer.env_steps();
    auto last_wait_log = start;
    while (trainer.env_steps() < c.max_env_steps && !copo::stop_requested()) {
      copo::learner::Batch acc;
      while (acc.env_steps < c.env_steps_per_batch && !copo::stop_requested()) {
        auto f = inbox.pop(500ms);
        if (!f) {
          if (std::chrono::steady_clock::now() - last_wait_log > 10s) {
            long rejects = 0;
            for (const auto& [k, v] : rejected) rejects += v;
            spdlog::info("waiting for fragments ({} actors matched, {} rejected so far{})",
                         inbox.matched(), rejects,
                         rejected.empty() ? "" : ", last reason: " + rejected.rbegin()->first);
            last_wait_log = std::chrono::steady_clock::now();
          }
          continue;
        }
        std::string reason;
        const long current = trainer.iteration();
        if (f->run_id() != run_id)
          reason = "run id";
        else if (f->config_digest() != digest)
          reason = "config digest";
        else if (static_cast<long>(f->policy_version()) > current)
          reason = "policy version from the future";
        else if (current - static_cast<long>(f->policy_version()) > max_policy_lag)
          reason = "stale policy";
        copo::learner::Batch b;
        if (reason.empty()) {
          try {
            b = copo::learner::from_fragment(*f);
            if (b.obs_dim != trainer.collector().obs_dim()) reason = "obs_dim";
          } catch (const copo::learner::WireError& e) {
            reason = "malformed";
            if (rejected[reason] < 5) spdlog::warn("rejected: {}", e.what());
          }
        }
        if (!reason.empty()) {
          ++rejected[reason];
          continue;
        }
        ++fragments;
        copo::learner::append_batch(acc, b);
      }
      if (copo::stop_requested()) break;
      const copo::learner::IterationStats s = trainer.train_on(acc);
      publish();
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double rate = (s.env_steps - start_steps) / elapsed;
      long rejects = 0;
      for (const auto& [k, v] : rejected) rejects += v;
      using copo::sim::Termination;
      const auto& m = s.metrics;
      csv << s.iteration << ',' << s.env_steps << ',' << s.agent_steps << ',' << m.agents_ended
          << ',' << m.rate(Termination::kSuccess) << ',' << m.rate(Termination::kCrash) << ','
          << m.rate(Termination::kOutOfRoad) << ',' << s.lcf_mean_deg << ',' << s.mean_kl << ','
          << rate << ',' << fragments << ',' << rejects << ',' << elapsed << '\n';
      csv.flush();
      std::printf(
          "iter %4ld | env %8ld/%ld | success %.3f crash %.3f | lcf %5.1f° | %5.0f env steps/s | "
          "actors %d | fragments %ld, rejected %ld\n",
          s.iteration, s.env_steps, c.max_env_steps, m.rate(Termination::kSuccess),
          m.rate(Termination::kCrash), s.lcf_mean_deg, rate, inbox.matched(), fragments, rejects);
      std::fflush(stdout);
      if (s.iteration % 10 == 0)
        copo::learner::write_checkpoint_file(run_dir + "/checkpoint.bin", trainer.checkpoint());
    }
    copo::learner::write_checkpoint_file(run_dir + "/checkpoint.bin", trainer.checkpoint());
    for (const auto& [k, v] : rejected) spdlog::info("rejected {} fragments: {}", v, k);
    spdlog::info("learner done at {} env steps", trainer.env_steps());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_learner: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
