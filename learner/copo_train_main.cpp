// copo_train: single-process training (sampling and CoPO / IPO updates in one process).
// Writes RUN_DIR/progress.csv, one row per iteration, and prints one progress line each.
// --write-config writes the resolved experiment instead (deploy/train.sh's run config).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "actor/config_flags.h"
#include "actor/experiment_config.h"
#include "common/framed_file.h"
#include "common/logging.h"
#include "common/stop_signal.h"
#include "learner/checkpoint.h"
#include "learner/gemm_threads.h"
#include "learner/local_trainer.h"
#include "learner/run_output.h"

int main(int argc, char** argv) {
  namespace L = copo::learner;
  CLI::App app{"Train CoPO or IPO on a scene in one process"};
  L::ConfigFlags flags;
  L::RunOutputSettings out;
  std::string log_level, resume_path, write_config;
  int threads = 0;
  flags.add_to(app, true);
  app.add_option("--write-config", write_config,
                 "write the experiment (the config with the flags and every --set applied) as "
                 "protobuf text here (-: standard output), checked, and exit without training");
  app.add_option("--resume", resume_path,
                 "checkpoint to continue from (counters, networks, optimisers)");
  app.add_option("--checkpoint-every", out.checkpoint_every, "iterations between checkpoints")
      ->check(CLI::PositiveNumber);
  app.add_option("--snapshot-every", out.snapshots.every,
                 "also keep a copy of the checkpoint every this many env steps, in "
                 "RUN_DIR/snapshots/ (0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--run-dir", out.run_dir, "where progress.csv and checkpoint.bin are written");
  app.add_option("--threads", threads,
                 "the update's threads (default: OMP_NUM_THREADS, else the cores), shared by its "
                 "update_threads tasks; a run is bit-reproducible for the same seed and threads")
      ->check(CLI::Range(1, 256));
  app.add_option("--log-level", log_level, "log level");
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
    copo::proto::Experiment merged;
    const L::TrainConfig c = flags.load(&merged);
    if (!write_config.empty()) {
      if (write_config == "-")
        std::fputs(L::experiment_text(merged).c_str(), stdout);
      else
        copo::write_file_atomically(write_config, L::experiment_text(merged));
      return 0;
    }
    const int gemm_threads = L::use_learner_threads(threads, c.update_threads);
    L::LocalTrainer trainer(c);
    if (!resume_path.empty()) {
      trainer.restore(L::read_checkpoint_file(resume_path));
      spdlog::info("resumed from {} at iteration {}, {} env steps", resume_path,
                   trainer.iteration(), trainer.env_steps());
    }
    out.resumed = !resume_path.empty();
    L::RunOutput output(out, trainer);
    copo::install_stop_handlers();
    L::log_run_start(trainer, gemm_threads, out.run_dir);
    while (trainer.env_steps() < c.max_env_steps && !copo::stop_requested()) {
      const long before = trainer.env_steps();
      const L::IterationStats s = trainer.train_iteration();
      output.iteration(trainer, s, {.num_agents = trainer.sampler().num_agents()}, before);
    }
    output.final_checkpoint(trainer);
    if (copo::stop_requested()) spdlog::info("stopped by signal");
    spdlog::info("policy parameter digest {:016x}", L::parameter_digest(trainer.policy()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_train: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
