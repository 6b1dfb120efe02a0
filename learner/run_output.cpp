#include "learner/run_output.h"

#include <cstdio>
#include <filesystem>

#include "common/logging.h"

namespace copo::learner {
namespace {

const std::string& made(const std::string& dir) {
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

void log_run_start(const CopoTrainer& t, int gemm_threads, const std::string& run_dir) {
  const TrainConfig& c = t.config();
  spdlog::info(
      "training {} on {} ({} agents, obs {}), {} env steps, batch {} env steps ({} scene(s) in "
      "turn, fragments of {}), {} GEMM threads, run dir {}",
      algorithm_name(c.algorithm), c.scene.scene, c.scene.num_agents, t.inputs().obs_dim,
      c.max_env_steps, c.batch_env_steps(), c.num_envs, c.fragment_steps(), gemm_threads, run_dir);
  spdlog::info("learner matmuls: {} (precision setting '{}')", t.backend_description(),
               c.precision);
}

RunOutput::RunOutput(const RunOutputSettings& settings, const CopoTrainer& trainer)
    : settings_(settings),
      checkpoint_path_(made(settings.run_dir) + "/checkpoint.bin"),
      progress_(settings.run_dir + "/progress.csv", settings.resumed),
      ends_(settings.run_dir + "/ends_by_source.csv", settings.resumed),
      start_(std::chrono::steady_clock::now()),
      start_steps_(trainer.env_steps()) {}

void RunOutput::iteration(const CopoTrainer& trainer, const IterationStats& s, ProgressExtras x,
                          long env_steps_before) {
  x.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  x.env_steps_per_s = (s.env_steps - start_steps_) / x.elapsed_s;
  x.max_env_steps = trainer.config().max_env_steps;
  progress_.row(s, x);
  ends_.rows(s);
  std::printf("%s\n", progress_line(s, x, settings_.distributed).c_str());
  std::fflush(stdout);
  if (s.iteration % settings_.checkpoint_every == 0)
    write_checkpoint_file(checkpoint_path_, trainer.checkpoint());
  write_snapshot_if_due(settings_.snapshots, settings_.run_dir, env_steps_before, trainer);
}

void RunOutput::final_checkpoint(const CopoTrainer& trainer) {
  write_checkpoint_file(checkpoint_path_, trainer.checkpoint());
  spdlog::info("checkpoint written: {} (iteration {}, {} env steps)", checkpoint_path_,
               trainer.iteration(), trainer.env_steps());
}

}  // namespace copo::learner
