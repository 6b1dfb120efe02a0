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

namespace {

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Train CoPO or IPO on a scene in one process"};
  std::string scene = "intersection", algo = "copo", run_dir = "runs/train", log_level, config_path,
              resume_path;
  int checkpoint_every = 10;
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
  app.add_option("--config", config_path,
                 "experiment config (protobuf text, deploy/configs/*.pbtxt); "
                 "flags given as well override it");
  app.add_option("--resume", resume_path,
                 "checkpoint to continue from (counters, networks, optimisers)");
  app.add_option("--checkpoint-every", checkpoint_every, "iterations between checkpoints")
      ->check(CLI::PositiveNumber);
  app.add_option("--run-dir", run_dir, "where progress.csv and checkpoint.bin are written");
  app.add_option("--set", overrides, "scene config override key=value (repeatable)");
  app.add_option("--log-level", log_level, "log level");
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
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
#undef COPO_FLAG
    c = base;
    for (const auto& kv : overrides) copo::sim::apply_scene_override(c.scene, kv);
    c.scene = copo::sim::resolve_scene_config(c.scene);
    copo::learner::validate(c);
    algo = copo::learner::algorithm_name(c.algorithm);
    scene = c.scene.scene;
    std::filesystem::create_directories(run_dir);
    const std::string csv_path = run_dir + "/progress.csv", ckpt_path = run_dir + "/checkpoint.bin";
    const bool append = !resume_path.empty() && std::filesystem::exists(csv_path);
    std::ofstream csv(csv_path, append ? std::ios::app : std::ios::trunc);
    if (!csv) throw std::runtime_error("cannot write " + csv_path);
    if (!append)
      csv << "iteration,env_steps,agent_steps,agents_ended,success_rate,crash_rate,out_of_road_"
             "rate,"
             "max_step_rate,episode_reward_mean,lcf_mean_deg,lcf_std_deg,kl,kl_coef,policy_loss,"
             "value_loss_individual,value_loss_neighbourhood,value_loss_global,lcf_s,samples_per_s,"
             "env_steps_per_s,sample_s,update_s,elapsed_s\n";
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
        "training {} on {} ({} agents, obs {}), {} env steps, batch {} env steps, run dir {}", algo,
        scene, c.scene.num_agents, trainer.collector().obs_dim(), c.max_env_steps,
        c.env_steps_per_batch, run_dir);
    const auto start = std::chrono::steady_clock::now();
    const long start_steps = trainer.env_steps();
    using copo::sim::Termination;
    while (trainer.env_steps() < c.max_env_steps && !copo::stop_requested()) {
      const copo::learner::IterationStats s = trainer.train_iteration();
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double iter_s = s.sample_seconds + s.update_seconds;
      const double env_rate = (s.env_steps - start_steps) / elapsed;
      const double eta = (c.max_env_steps - s.env_steps) / std::max(env_rate, 1e-9);
      const auto& m = s.metrics;
      const double reward_mean = m.agents_ended > 0 ? m.reward_sum / m.agents_ended : 0.0;
      csv << s.iteration << ',' << s.env_steps << ',' << s.agent_steps << ',' << m.agents_ended
          << ',' << m.rate(Termination::kSuccess) << ',' << m.rate(Termination::kCrash) << ','
          << m.rate(Termination::kOutOfRoad) << ',' << m.rate(Termination::kMaxStep) << ','
          << reward_mean << ',' << s.lcf_mean_deg << ',' << s.lcf_std_deg << ',' << s.mean_kl << ','
          << s.kl_coef << ',' << s.policy_loss << ',' << s.value_loss[0] << ',' << s.value_loss[1]
          << ',' << s.value_loss[2] << ',' << s.lcf_s << ',' << s.batch_agent_steps / iter_s << ','
          << env_rate << ',' << s.sample_seconds << ',' << s.update_seconds << ',' << elapsed
          << '\n';
      csv.flush();
      std::printf(
          "iter %4ld | env %8ld/%ld | success %.3f crash %.3f out %.3f (%ld ended) | reward %7.2f "
          "| "
          "lcf %5.1f±%4.1f° | kl %.4f | %6.0f env steps/s | elapsed %s | ETA %s\n",
          s.iteration, s.env_steps, c.max_env_steps, m.rate(Termination::kSuccess),
          m.rate(Termination::kCrash), m.rate(Termination::kOutOfRoad), m.agents_ended, reward_mean,
          s.lcf_mean_deg, s.lcf_std_deg, s.mean_kl, env_rate, clock_text(elapsed).c_str(),
          clock_text(eta).c_str());
      std::fflush(stdout);
      if (s.iteration % checkpoint_every == 0) save();
    }
    save();
    if (copo::stop_requested()) spdlog::info("stopped by signal");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_train: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
