// copo_eval: evaluates a trained population from its checkpoint (the seed paper's protocol:
// stochastic actions, LCF drawn from the learned distribution, 20 episodes), optionally with a
// share of the vehicles driven by the rule-based driver (generalisation, seed appendix F).
// Prints mean ± std over episodes; --json / --csv write them for tables and reports. With
// --run-dir it applies the test-figure protocols of learner/eval_protocols.h to a run's final
// checkpoint and snapshots instead (final, last3, authors), side by side.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/logging.h"
#include "learner/checkpoint.h"
#include "learner/copo_trainer.h"
#include "learner/eval_protocols.h"
#include "learner/evaluation.h"
#include "learner/experiment_config.h"
#include "learner/gemm_threads.h"
#include "sim/render/trajectory_renderer.h"

namespace {

std::string ms_json(const copo::learner::MeanStd& m) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "{\"mean\": %.6g, \"std\": %.6g}", m.mean, m.std);
  return buf;
}

using copo::learner::EvaluationSummary;

// `episodes` episodes of the checkpoint loaded in `trainer`, with `lcf` (common episode seeds
// for every checkpoint, so that differences are the policies').
EvaluationSummary evaluate_loaded(copo::learner::CopoTrainer& trainer,
                                  const copo::learner::TrainConfig& c,
                                  const copo::learner::LcfDistribution& lcf, int episodes,
                                  uint64_t seed, double idm_fraction, int num_agents) {
  copo::sim::SceneConfig sc = c.scene;
  sc.idm_fraction = idm_fraction;
  if (num_agents > 0) sc.num_agents = num_agents;
  sc = copo::sim::resolve_scene_config(sc);
  copo::sim::Scene s(sc);
  const int wanted = trainer.policy().input_size() - (c.uses_lcf() ? 1 : 0);
  if (s.obs_dim() != wanted)
    throw std::runtime_error("its policy expects observations of " + std::to_string(wanted) +
                             " values, " + sc.scene + " gives " + std::to_string(s.obs_dim()));
  copo::Rng rng(seed * 7919ULL + 0xE7A1ULL);
  std::vector<copo::learner::EpisodeOutcome> eps;
  for (int e = 0; e < episodes; ++e)
    eps.push_back(copo::learner::run_episode(s, c, trainer.policy(), lcf,
                                             1000000007ULL + seed * 100003ULL + e, rng));
  return copo::learner::summarise(std::move(eps));
}

// Opens `path` for appending rows, writing `header` first when the file is new.
std::ofstream open_csv(const std::string& path, const char* header) {
  const bool fresh = !std::filesystem::exists(path);
  std::ofstream out(path, std::ios::app);
  if (!out) throw std::runtime_error("cannot write " + path);
  if (fresh) out << header;
  return out;
}

int evaluate_run(const std::string& run_dir, const std::vector<std::string>& protocols,
                 int episodes, uint64_t seed, double idm_fraction, int num_agents,
                 std::string label, const std::string& csv_path) {
  namespace L = copo::learner;
  const copo::proto::Checkpoint final_ckpt = L::read_checkpoint_file(run_dir + "/checkpoint.bin");
  const L::TrainConfig c = L::from_saved_proto(final_ckpt.config());
  L::CopoTrainer trainer(c);
  trainer.restore(final_ckpt);
  const L::LcfDistribution final_lcf = trainer.lcf();
  const long final_steps = trainer.env_steps();
  if (label.empty()) label = L::algorithm_name(c.algorithm);
  const auto all = L::list_run_checkpoints(run_dir, final_steps);
  const L::ProgressTable progress = L::ProgressTable::read(run_dir + "/progress.csv");
  // Each (checkpoint, LCF) evaluated once however many protocols select it.
  std::map<std::pair<std::string, bool>, EvaluationSummary> done;
  auto eval = [&](const L::RunCheckpoint& k, bool with_final_lcf) -> const EvaluationSummary& {
    const auto key = std::make_pair(k.path, with_final_lcf || k.is_final);
    auto it = done.find(key);
    if (it != done.end()) return it->second;
    trainer.restore(L::read_checkpoint_file(k.path));
    const L::LcfDistribution lcf = with_final_lcf ? final_lcf : trainer.lcf();
    EvaluationSummary r =
        evaluate_loaded(trainer, c, lcf, episodes, seed, idm_fraction, num_agents);
    std::printf("  %s at %ld env steps%s: success %.3f failures/episode %.1f reward %.1f\n",
                k.path.c_str(), k.env_steps, with_final_lcf ? " (final LCF)" : "", r.success.mean,
                r.failures.mean, r.reward.mean);
    std::fflush(stdout);
    return done.emplace(key, std::move(r)).first->second;
  };
  struct Row {
    std::string protocol, checkpoints;
    double success = 0, failures = 0, reward = 0, crash = 0, out_of_road = 0;
    int count = 0;
  };
  std::vector<Row> rows;
  for (const std::string& p : protocols) {
    Row row;
    row.protocol = p;
    const bool authors = p == "authors";
    const auto chosen = p == "final"   ? L::select_last(all, 1)
                        : p == "last3" ? L::select_last(all, 3)
                                       : L::select_authors(all, progress);
    const EvaluationSummary* best = nullptr;
    for (const L::RunCheckpoint& k : chosen) {
      const EvaluationSummary& r = eval(k, authors);
      row.checkpoints += (row.checkpoints.empty() ? "" : ";") + std::to_string(k.env_steps);
      if (authors) {
        if (!best || r.success.mean > best->success.mean) best = &r;
        continue;
      }
      row.success += r.success.mean;
      row.failures += r.failures.mean;
      row.reward += r.reward.mean;
      row.crash += r.crash.mean;
      row.out_of_road += r.out_of_road.mean;
      ++row.count;
    }
    if (authors && best) {
      row.success = best->success.mean;
      row.failures = best->failures.mean;
      row.reward = best->reward.mean;
      row.crash = best->crash.mean;
      row.out_of_road = best->out_of_road.mean;
      row.count = static_cast<int>(chosen.size());
    } else if (row.count > 0) {
      for (double* v : {&row.success, &row.failures, &row.reward, &row.crash, &row.out_of_road})
        *v /= row.count;
    }
    std::printf(
        "%s %s %s | %d checkpoint(s) (%s env steps) x %d episodes | success %.3f crash %.3f out "
        "%.3f | failures/episode %.1f | reward %.1f\n",
        label.c_str(), c.scene.scene.c_str(), p.c_str(), static_cast<int>(chosen.size()),
        row.checkpoints.c_str(), episodes, row.success, row.crash, row.out_of_road, row.failures,
        row.reward);
    std::fflush(stdout);
    rows.push_back(row);
  }
  if (!csv_path.empty()) {
    std::ofstream out = open_csv(csv_path,
                                 "run,algorithm,scene,protocol,checkpoints,episodes,success,crash,"
                                 "out_of_road,failures,reward\n");
    for (const Row& r : rows)
      out << run_dir << ',' << label << ',' << c.scene.scene << ',' << r.protocol << ','
          << r.checkpoints << ',' << episodes << ',' << r.success << ',' << r.crash << ','
          << r.out_of_road << ',' << r.failures << ',' << r.reward << '\n';
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Evaluate a trained population from its checkpoint"};
  std::string ckpt_path, scene, json_path, csv_path, log_level, label, run_dir, protocol_csv;
  std::vector<std::string> protocols;
  int episodes = 20, num_agents = -1, at = 300, window = 25, width = 1600;
  std::string trajectory_path;
  uint64_t seed = 0;
  std::vector<double> fractions;
  auto* ckpt_opt = app.add_option("--checkpoint", ckpt_path, "checkpoint.bin of a run");
  auto* run_opt = app.add_option(
      "--run-dir", run_dir,
      "a run directory: evaluate its checkpoints under --protocols (final, last3, authors)");
  ckpt_opt->excludes(run_opt);
  app.add_option("--protocols", protocols,
                 "with --run-dir: final (the final checkpoint), last3 (mean of the last three "
                 "checkpoints), authors (best of the top 5 snapshots by training reward plus the "
                 "final, with the final LCF); default all three")
      ->delimiter(',')
      ->check(CLI::IsMember({"final", "last3", "authors"}));
  app.add_option("--protocol-csv", protocol_csv,
                 "with --run-dir: append one row per protocol here (header if new)");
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
  if (ckpt_path.empty() && run_dir.empty()) {
    std::fprintf(stderr, "copo_eval: error: give --checkpoint or --run-dir\n");
    return 2;
  }
  if (protocols.empty()) protocols = {"final", "last3", "authors"};
  try {
    copo::init_logging(log_level);
    // One scene's agents per forward pass: one thread is fastest (measured 3x faster than two
    // contending threads on the 2-core EPYC).
    copo::learner::use_gemm_threads(1);
    if (!run_dir.empty())
      return evaluate_run(run_dir, protocols, episodes, seed, fractions.front(), num_agents, label,
                          protocol_csv);
    const copo::proto::Checkpoint ckpt = copo::learner::read_checkpoint_file(ckpt_path);
    copo::learner::TrainConfig c = copo::learner::from_saved_proto(ckpt.config());
    if (!scene.empty() && scene != c.scene.scene)
      throw std::runtime_error("checkpoint " + ckpt_path + " was trained on " + c.scene.scene +
                               ", not on " + scene);
    copo::learner::CopoTrainer trainer(c);
    trainer.restore(ckpt);  // checks every shape against the config
    const std::string algo = label.empty() ? copo::learner::algorithm_name(c.algorithm) : label;
    std::vector<std::pair<double, copo::learner::EvaluationSummary>> results;
    for (double f : fractions) {
      try {
        results.emplace_back(
            f, evaluate_loaded(trainer, c, trainer.lcf(), episodes, seed, f, num_agents));
      } catch (const std::runtime_error& e) {
        throw std::runtime_error("checkpoint " + ckpt_path + ": " + e.what());
      }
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
      std::ofstream out = open_csv(
          csv_path,
          "algorithm,scene,idm_fraction,env_steps,episodes,success_mean,success_std,crash_mean,"
          "out_of_road_mean,max_step_mean,reward_mean,failures_mean,failures_std,efficiency_mean,"
          "safety_mean,checkpoint\n");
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
