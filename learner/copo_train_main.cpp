// copo_train: single-process training (sampling and CoPO / IPO updates in one process).
// Writes RUN_DIR/progress.csv, one row per iteration, and prints one progress line each.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>

#include "common/logging.h"
#include "learner/copo_trainer.h"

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
  std::string scene = "intersection", algo = "copo", run_dir = "runs/train", log_level;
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
  app.add_option("--run-dir", run_dir, "where progress.csv is written");
  app.add_option("--set", overrides, "scene config override key=value (repeatable)");
  app.add_option("--log-level", log_level, "log level");
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
    c.scene.scene = scene;
    for (const auto& kv : overrides) copo::sim::apply_scene_override(c.scene, kv);
    c.algorithm = copo::learner::parse_algorithm(algo);
    c.scene = copo::sim::resolve_scene_config(c.scene);
    copo::learner::validate(c);
    std::filesystem::create_directories(run_dir);
    const std::string csv_path = run_dir + "/progress.csv";
    std::ofstream csv(csv_path);
    if (!csv) throw std::runtime_error("cannot write " + csv_path);
    csv << "iteration,env_steps,agent_steps,agents_ended,success_rate,crash_rate,out_of_road_rate,"
           "max_step_rate,episode_reward_mean,lcf_mean_deg,lcf_std_deg,kl,kl_coef,policy_loss,"
           "value_loss_individual,value_loss_neighbourhood,value_loss_global,lcf_s,samples_per_s,"
           "env_steps_per_s,sample_s,update_s,elapsed_s\n";
    copo::learner::CopoTrainer trainer(c);
    spdlog::info(
        "training {} on {} ({} agents, obs {}), {} env steps, batch {} env steps, run dir {}", algo,
        scene, c.scene.num_agents, trainer.collector().obs_dim(), c.max_env_steps,
        c.env_steps_per_batch, run_dir);
    const auto start = std::chrono::steady_clock::now();
    using copo::sim::Termination;
    while (trainer.env_steps() < c.max_env_steps) {
      const copo::learner::IterationStats s = trainer.train_iteration();
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double iter_s = s.sample_seconds + s.update_seconds;
      const double env_rate = s.env_steps / elapsed;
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
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_train: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
