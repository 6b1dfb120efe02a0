// copo_train: single-process training (sampling and CoPO / IPO updates in one process).
// Writes RUN_DIR/progress.csv, one row per iteration, and prints one progress line each.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>

#include "common/logging.h"
#include "common/stop_signal.h"
#include "learner/checkpoint.h"
#include "learner/copo_trainer.h"
#include "learner/experiment_config.h"
#include "learner/gemm_threads.h"
#include "learner/progress_log.h"
#include "learner/snapshots.h"

int main(int argc, char** argv) {
  CLI::App app{"Train CoPO or IPO on a scene in one process"};
  std::string scene = "intersection", algo = "copo", run_dir = "runs/train", log_level, config_path,
              resume_path;
  int checkpoint_every = 10, threads = 0;
  copo::learner::SnapshotSchedule snapshots;
  std::vector<std::string> overrides;
  copo::learner::TrainConfig c;
  app.add_option("--scene", scene,
                 "roundabout | intersection | tollgate | bottleneck | parking_lot");
  app.add_option("--algo", algo, "copo | ipo | copo_fixed_lcf");
  app.add_option("--steps", c.max_env_steps, "env steps to train for")->check(CLI::PositiveNumber);
  app.add_option("--seed", c.seed, "seed of networks, sampling and episodes");
  app.add_option("--batch", c.env_steps_per_batch, "env steps per train batch")
      ->check(CLI::PositiveNumber);
  app.add_option("--epochs", c.sgd_epochs, "SGD epochs per batch")->check(CLI::PositiveNumber);
  app.add_option("--minibatch", c.minibatch, "agent transitions per minibatch")
      ->check(CLI::PositiveNumber);
  app.add_option("--hidden", c.hidden, "hidden units per layer")->check(CLI::PositiveNumber);
  app.add_option("--lr", c.lr, "learning rate");
  app.add_option("--kl-coef", c.kl_coef, "initial KL coefficient");
  app.add_option("--lcf-deg", c.lcf_init_degrees,
                 "initial (or, with copo_fixed_lcf, fixed) LCF angle");
  app.add_option("--neighbourhood-radius", c.neighbourhood_radius, "d_n in metres");
  app.add_option("--matmul", c.matmul, "the update's products: onednn | eigen (the reference)")
      ->check(CLI::IsMember({"onednn", "eigen"}));
  app.add_option("--precision", c.precision, "oneDNN precision: auto | fp32 | bf16")
      ->check(CLI::IsMember({"auto", "fp32", "bf16"}));
  app.add_option("--config", config_path,
                 "experiment config (protobuf text, deploy/configs/*.pbtxt); "
                 "flags given as well override it");
  app.add_option("--resume", resume_path,
                 "checkpoint to continue from (counters, networks, optimisers)");
  app.add_option("--checkpoint-every", checkpoint_every, "iterations between checkpoints")
      ->check(CLI::PositiveNumber);
  app.add_option("--snapshot-every", snapshots.every,
                 "also keep a copy of the checkpoint every this many env steps, in "
                 "RUN_DIR/snapshots/ (0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--run-dir", run_dir, "where progress.csv and checkpoint.bin are written");
  app.add_option("--set", overrides, "scene config override key=value (repeatable)");
  app.add_option("--threads", threads,
                 "GEMM threads of the update (default: OMP_NUM_THREADS, else the cores); a run "
                 "is bit-reproducible for the same seed and thread count")
      ->check(CLI::Range(1, 256));
  app.add_option("--log-level", log_level, "log level");
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
    const int gemm_threads = copo::learner::use_gemm_threads(threads);
    // The config file (or the paper preset), then every flag the user gave on top.
    copo::learner::TrainConfig base = config_path.empty()
                                          ? copo::learner::preset("paper")
                                          : copo::learner::load_experiment_file(config_path);
    auto given = [&](const char* flag) { return app.count(flag) > 0; };
    if (given("--scene") || config_path.empty()) base.scene.scene = scene;
    if (given("--algo") || config_path.empty())
      base.algorithm = copo::learner::parse_algorithm(algo);
    if (given("--scene") && !config_path.empty()) base.scene.num_agents = -1;
#define COPO_FLAG(flag, field) \
  if (given(flag)) base.field = c.field;
    COPO_FLAG("--steps", max_env_steps)
    COPO_FLAG("--seed", seed)
    COPO_FLAG("--batch", env_steps_per_batch)
    COPO_FLAG("--epochs", sgd_epochs)
    COPO_FLAG("--minibatch", minibatch)
    COPO_FLAG("--hidden", hidden)
    COPO_FLAG("--lr", lr)
    COPO_FLAG("--kl-coef", kl_coef)
    COPO_FLAG("--lcf-deg", lcf_init_degrees)
    COPO_FLAG("--neighbourhood-radius", neighbourhood_radius)
    COPO_FLAG("--matmul", matmul)
    COPO_FLAG("--precision", precision)
#undef COPO_FLAG
    c = base;
    for (const auto& kv : overrides) copo::sim::apply_scene_override(c.scene, kv);
    c.scene = copo::sim::resolve_scene_config(c.scene);
    copo::learner::validate(c);
    algo = copo::learner::algorithm_name(c.algorithm);
    scene = c.scene.scene;
    std::filesystem::create_directories(run_dir);
    const std::string csv_path = run_dir + "/progress.csv", ckpt_path = run_dir + "/checkpoint.bin";
    copo::learner::ProgressLog progress(csv_path, !resume_path.empty());
    copo::learner::CopoTrainer trainer(c);
    if (!resume_path.empty()) {
      trainer.restore(copo::learner::read_checkpoint_file(resume_path));
      spdlog::info("resumed from {} at iteration {}, {} env steps", resume_path,
                   trainer.iteration(), trainer.env_steps());
    }
    copo::install_stop_handlers();
    auto save = [&] {
      copo::learner::write_checkpoint_file(ckpt_path, trainer.checkpoint());
      spdlog::info("checkpoint written: {} (iteration {}, {} env steps)", ckpt_path,
                   trainer.iteration(), trainer.env_steps());
    };
    spdlog::info(
        "training {} on {} ({} agents, obs {}), {} env steps, batch {} env steps ({} scene(s) "
        "in turn, fragments of {}), {} GEMM threads, run dir {}",
        algo, scene, c.scene.num_agents, trainer.collector().obs_dim(), c.max_env_steps,
        c.batch_env_steps(), c.num_envs, c.fragment_steps(), gemm_threads, run_dir);
    spdlog::info("learner matmuls: {} (precision setting '{}')", trainer.backend_description(),
                 c.precision);
    const auto start = std::chrono::steady_clock::now();
    const long start_steps = trainer.env_steps();
    while (trainer.env_steps() < c.max_env_steps && !copo::stop_requested()) {
      const long before = trainer.env_steps();
      const copo::learner::IterationStats s = trainer.train_iteration();
      copo::learner::ProgressExtras x;
      x.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      x.env_steps_per_s = (s.env_steps - start_steps) / x.elapsed_s;
      x.max_env_steps = c.max_env_steps;
      x.num_agents = trainer.collector().num_agents();
      progress.row(s, x);
      std::printf("%s\n", copo::learner::progress_line(s, x, false).c_str());
      std::fflush(stdout);
      if (s.iteration % checkpoint_every == 0) save();
      copo::learner::write_snapshot_if_due(snapshots, run_dir, before, trainer);
    }
    save();
    if (copo::stop_requested()) spdlog::info("stopped by signal");
    spdlog::info("policy parameter digest {:016x}",
                 copo::learner::parameter_digest(trainer.policy()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_train: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
