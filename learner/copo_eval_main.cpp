// copo_eval: evaluates a trained population from its checkpoint (the seed paper's protocol:
// stochastic actions, LCF drawn from the learned distribution, 20 episodes), optionally with a
// share of the vehicles driven by the rule-based driver (generalisation, seed appendix F).
// Prints mean ± std over episodes; --json / --csv write them for tables and reports.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/logging.h"
#include "learner/checkpoint.h"
#include "learner/copo_trainer.h"
#include "learner/evaluation.h"
#include "learner/experiment_config.h"
#include "sim/render/trajectory_renderer.h"

namespace {

std::string ms_json(const copo::learner::MeanStd& m) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "{\"mean\": %.6g, \"std\": %.6g}", m.mean, m.std);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Evaluate a trained population from its checkpoint"};
  std::string ckpt_path, scene, json_path, csv_path, log_level, label;
  int episodes = 20, num_agents = -1, at = 300, window = 25, width = 1600;
  std::string trajectory_path;
  uint64_t seed = 0;
  std::vector<double> fractions;
  app.add_option("--checkpoint", ckpt_path, "checkpoint.bin of a run")->required();
  app.add_option("--scene", scene, "the scene (checked against the checkpoint's)");
  app.add_option("--episodes", episodes, "episodes per setting")->check(CLI::Range(1, 100000));
  app.add_option("--idm-fraction,--idm-fractions", fractions,
                 "shares of vehicles driven by the rule-based driver, e.g. 0,0.25,0.5,0.75")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 0.95));
  app.add_option("--num-agents", num_agents, "vehicles per scene (default: the run's)");
  app.add_option("--seed", seed, "evaluation seed (episode seeds differ from training's)");
  app.add_option("--label", label, "the algorithm's name in tables (default: the run's)");
  app.add_option("--json", json_path, "write the results as JSON here");
  app.add_option("--csv", csv_path, "append one CSV row per setting here (header if new)");
  app.add_option("--trajectory", trajectory_path,
                 "also write a trajectory figure of the trained population (PNG) from one more "
                 "episode, at the first idm fraction");
  app.add_option("--at", at, "the figure's centre step")->check(CLI::PositiveNumber);
  app.add_option("--window", window, "steps before and after the centre")
      ->check(CLI::Range(1, 500));
  app.add_option("--width", width, "figure width in pixels")->check(CLI::Range(200, 8000));
  app.add_option("--log-level", log_level, "log level");
  CLI11_PARSE(app, argc, argv);
  if (fractions.empty()) fractions = {0.0};
  try {
    copo::init_logging(log_level);
    const copo::proto::Checkpoint ckpt = copo::learner::read_checkpoint_file(ckpt_path);
    copo::learner::TrainConfig c = copo::learner::from_proto(ckpt.config());
    if (!scene.empty() && scene != c.scene.scene)
      throw std::runtime_error("checkpoint " + ckpt_path + " was trained on " + c.scene.scene +
                               ", not on " + scene);
    copo::learner::CopoTrainer trainer(c);
    trainer.restore(ckpt);  // checks every shape against the config
    const std::string algo = label.empty() ? copo::learner::algorithm_name(c.algorithm) : label;
    std::vector<std::pair<double, copo::learner::EvaluationSummary>> results;
    for (double f : fractions) {
      copo::sim::SceneConfig sc = c.scene;
      sc.idm_fraction = f;
      if (num_agents > 0) sc.num_agents = num_agents;
      sc = copo::sim::resolve_scene_config(sc);
      copo::sim::Scene s(sc);
      const int wanted = trainer.policy().input_size() - (c.uses_lcf() ? 1 : 0);
      if (s.obs_dim() != wanted)
        throw std::runtime_error("checkpoint " + ckpt_path +
                                 ": its policy expects observations of " + std::to_string(wanted) +
                                 " values, " + sc.scene + " gives " + std::to_string(s.obs_dim()));
      copo::Rng rng(seed * 7919ULL + 0xE7A1ULL);
      std::vector<copo::learner::EpisodeOutcome> eps;
      for (int e = 0; e < episodes; ++e)
        eps.push_back(copo::learner::run_episode(s, c, trainer.policy(), trainer.lcf(),
                                                 1000000007ULL + seed * 100003ULL + e, rng));
      results.emplace_back(f, copo::learner::summarise(std::move(eps)));
      const auto& r = results.back().second;
      std::printf(
          "%s %s idm %.2f | %d episodes | success %.3f±%.3f crash %.3f±%.3f out %.3f±%.3f "
          "max-step %.3f | reward %.1f±%.1f | failures/episode %.1f±%.1f | efficiency %.4f | "
          "safety %.1f\n",
          algo.c_str(), c.scene.scene.c_str(), f, episodes, r.success.mean, r.success.std,
          r.crash.mean, r.crash.std, r.out_of_road.mean, r.out_of_road.std, r.max_step.mean,
          r.reward.mean, r.reward.std, r.failures.mean, r.failures.std, r.efficiency.mean,
          r.safety.mean);
      std::fflush(stdout);
    }
    if (!trajectory_path.empty()) {
      copo::sim::SceneConfig sc = c.scene;
      sc.idm_fraction = fractions.front();
      if (num_agents > 0) sc.num_agents = num_agents;
      copo::sim::Scene s(copo::sim::resolve_scene_config(sc));
      copo::render::TrajectoryWindow rec;
      rec.first_step = at - window;
      copo::Rng rng(seed * 7919ULL + 0x7EA7ULL);
      copo::learner::run_episode(
          s, c, trainer.policy(), trainer.lcf(), 2000000011ULL + seed, rng,
          [&](const copo::sim::Scene& scene, const copo::sim::StepResult& r) {
            if (r.episode_step >= at - window && r.episode_step <= at + window) {
              rec.snapshots.emplace_back();
              scene.vehicles(rec.snapshots.back());
            }
          });
      if (static_cast<int>(rec.snapshots.size()) <= window)
        throw std::runtime_error("--trajectory: the episode ended before step " +
                                 std::to_string(at) + "; lower --at");
      rec.centre_index = window;
      copo::render::TrajectoryOptions opt;
      opt.width_px = width;
      copo::render::render_trajectory_png(s.network(), rec, trajectory_path, opt);
      std::printf("wrote %s (steps %d-%d of an evaluation episode)\n", trajectory_path.c_str(),
                  rec.first_step, rec.first_step + static_cast<int>(rec.snapshots.size()) - 1);
    }
    if (!json_path.empty()) {
      std::ostringstream j;
      j << "{\"checkpoint\": \"" << ckpt_path << "\", \"scene\": \"" << c.scene.scene
        << "\", \"algorithm\": \"" << algo << "\", \"env_steps\": " << trainer.env_steps()
        << ", \"iteration\": " << trainer.iteration() << ", \"episodes\": " << episodes
        << ", \"results\": [";
      for (size_t k = 0; k < results.size(); ++k) {
        const auto& r = results[k].second;
        j << (k ? ", " : "") << "{\"idm_fraction\": " << results[k].first
          << ", \"success\": " << ms_json(r.success) << ", \"crash\": " << ms_json(r.crash)
          << ", \"out_of_road\": " << ms_json(r.out_of_road)
          << ", \"max_step\": " << ms_json(r.max_step) << ", \"reward\": " << ms_json(r.reward)
          << ", \"efficiency\": " << ms_json(r.efficiency) << ", \"safety\": " << ms_json(r.safety)
          << ", \"failures\": " << ms_json(r.failures) << "}";
      }
      j << "]}\n";
      std::ofstream out(json_path);
      if (!(out << j.str())) throw std::runtime_error("cannot write " + json_path);
    }
    if (!csv_path.empty()) {
      const bool fresh = !std::filesystem::exists(csv_path);
      std::ofstream out(csv_path, std::ios::app);
      if (!out) throw std::runtime_error("cannot write " + csv_path);
      if (fresh)
        out << "algorithm,scene,idm_fraction,env_steps,episodes,success_mean,success_std,"
               "crash_mean,out_of_road_mean,max_step_mean,reward_mean,failures_mean,"
               "failures_std,efficiency_mean,safety_mean,checkpoint\n";
      for (const auto& [f, r] : results)
        out << algo << ',' << c.scene.scene << ',' << f << ',' << trainer.env_steps() << ','
            << episodes << ',' << r.success.mean << ',' << r.success.std << ',' << r.crash.mean
            << ',' << r.out_of_road.mean << ',' << r.max_step.mean << ',' << r.reward.mean << ','
            << r.failures.mean << ',' << r.failures.std << ',' << r.efficiency.mean << ','
            << r.safety.mean << ',' << ckpt_path << '\n';
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_eval: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
