// copo_learner: the distributed learner of a run (learner/learner_runtime.h): trains on the
// fragments of copo_actor processes and publishes each new policy over Fast DDS.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "actor/experiment_config.h"
#include "common/dds/dds_flags.h"
#include "common/logging.h"
#include "common/stop_signal.h"
#include "learner/gemm_threads.h"
#include "learner/learner_runtime.h"

int main(int argc, char** argv) {
  namespace L = copo::learner;
  CLI::App app{"Distributed learner: trains on fragments from copo_actor processes"};
  std::string config_path, log_level;
  int threads = 0;
  long steps = -1;
  L::LearnerSettings s;
  s.output.run_dir = "runs/learner";
  s.output.distributed = true;
  copo::dds::DdsFlags dds;
  app.add_option("--config", config_path, "experiment config (deploy/configs/*.pbtxt)")->required();
  app.add_option("--snapshot-every", s.output.snapshots.every,
                 "also keep a copy of the checkpoint every this many env steps, in "
                 "RUN_DIR/snapshots/ (0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--run-dir", s.output.run_dir, "progress.csv, checkpoint.bin and the log go here");
  app.add_option("--run-id", s.run_id, "DDS partition: actors of the same run id only");
  app.add_option("--max-policy-lag", s.max_policy_lag,
                 "oldest accepted policy version behind the current; 0 = synchronous")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--sync-actors", s.sync_actors,
                 "synchronous mode: actors 0..N-1 each sample batch / N env steps per version")
      ->check(CLI::Range(1, 1024));
  app.add_option("--steps", steps, "env steps to train for (default: the config's)");
  app.add_option("--resume", s.resume, "checkpoint to continue from");
  app.add_option("--checkpoint-every", s.output.checkpoint_every, "iterations between checkpoints")
      ->check(CLI::PositiveNumber);
  app.add_option("--actor-timeout", s.actor_timeout_s, "seconds without a heartbeat: actor gone")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-fragment-transitions", s.max_transitions,
                 "larger fragments are refused as oversized")
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", threads,
                 "the update's threads (default: OMP_NUM_THREADS, else the cores), shared by its "
                 "update_threads tasks; a synchronous run is bit-reproducible for the same seed "
                 "and threads")
      ->check(CLI::Range(1, 256));
  app.add_option("--log-level", log_level, "log level");
  copo::dds::add_dds_flags(app, dds);
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
    const L::TrainConfig config = L::load_experiment_file(config_path);
    spdlog::info("learner: {} update task(s), {} GEMM thread(s) each", config.update_threads,
                 L::use_learner_threads(threads, config.update_threads));
    s.dds = copo::dds::resolve_dds_flags(dds, "learner");
    s.output.resumed = !s.resume.empty();
    L::Learner learner(s, config, steps);
    copo::install_stop_handlers();
    learner.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_learner: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
