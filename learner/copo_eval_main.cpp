// copo_eval: evaluates a trained population from its export or checkpoint (the seed paper's
// protocol: stochastic actions, LCF drawn from the learned distribution, 20 episodes),
// optionally with a share of the vehicles driven by the rule-based driver (generalisation, seed
// appendix F). Prints mean ± std over episodes; --json / --csv write them. With --run-dir it
// applies the test-figure protocols (final, last3, authors) to a run's files instead.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "common/logging.h"
#include "learner/gemm_threads.h"
#include "learner/population_eval.h"

int main(int argc, char** argv) {
  namespace L = copo::learner;
  CLI::App app{"Evaluate a trained population from its export or checkpoint"};
  std::string path, scene, json_path, csv_path, log_level, label, run_dir, protocol_csv;
  std::vector<std::string> protocols = {"final", "last3", "authors"}, settings;
  std::vector<double> fractions = {0.0};
  L::EvalSettings es;
  L::TrajectoryFigure fig;
  auto* file_opt = app.add_option("--checkpoint,--policy", path,
                                  "a run's policy export (policy.bin) or checkpoint.bin");
  app.add_option("--run-dir", run_dir, "a run directory: evaluate its files under --protocols")
      ->excludes(file_opt);
  app.add_option("--protocols", protocols,
                 "with --run-dir: final, last3 (mean of the last three), authors (best of the "
                 "top 5 snapshots by training reward plus the final, with the final LCF)")
      ->delimiter(',')
      ->check(CLI::IsMember({"final", "last3", "authors"}));
  app.add_option("--protocol-csv", protocol_csv, "with --run-dir: append a row per protocol");
  app.add_option("--scene", scene, "the scene (checked against the run's)");
  app.add_option("--episodes", es.episodes, "episodes per setting")->check(CLI::Range(1, 100000));
  app.add_option("--idm-fraction,--idm-fractions", fractions,
                 "shares of vehicles driven by the rule-based driver, e.g. 0,0.25,0.5,0.75")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 0.95));
  app.add_option("--num-agents", es.num_agents, "vehicles per scene (default: the run's)");
  app.add_option("--set", settings, "a config field key=value for the evaluation (repeatable)");
  app.add_option("--seed", es.seed, "evaluation seed (episode seeds differ from training's)");
  app.add_option("--label", label, "the algorithm's name in tables (default: the run's)");
  app.add_option("--json", json_path, "write the results as JSON here");
  app.add_option("--csv", csv_path, "append one CSV row per setting here (header if new)");
  app.add_option("--trajectory", fig.path, "also write a trajectory figure (PNG) of one episode");
  app.add_option("--at", fig.at, "the figure's centre step")->check(CLI::PositiveNumber);
  app.add_option("--window", fig.window, "steps before and after")->check(CLI::Range(1, 500));
  app.add_option("--width", fig.width, "figure width in pixels")->check(CLI::Range(200, 8000));
  app.add_option("--log-level", log_level, "log level");
  bool csv_header = false;
  app.add_flag("--csv-header", csv_header,
               "print the columns of --csv and exit (scripts keeping older files check them)");
  CLI11_PARSE(app, argc, argv);
  if (csv_header) {
    std::fputs(L::kEvaluationCsvHeader, stdout);
    return 0;
  }
  try {
    copo::init_logging(log_level);
    if (path.empty() && run_dir.empty()) throw std::runtime_error("give --checkpoint or --run-dir");
    L::use_gemm_threads(1);  // one scene's agents per pass: one thread is fastest
    es.idm_fraction = fractions.front();
    if (!run_dir.empty()) {
      L::TrainConfig c;
      const auto rows = L::evaluate_run(run_dir, protocols, es, settings, label, &c);
      const std::string name = label.empty() ? L::algorithm_name(c.algorithm) : label;
      if (!protocol_csv.empty())
        L::append_protocol_csv(protocol_csv, run_dir, name, c.scene.scene, es.episodes, rows);
      return 0;
    }
    const L::TrainedPolicy p = L::load_trained_policy(path, settings);
    if (!scene.empty() && scene != p.config.scene.scene)
      throw std::runtime_error(path + " was trained on " + p.config.scene.scene + ", not on " +
                               scene);
    const std::string name = label.empty() ? L::algorithm_name(p.config.algorithm) : label;
    const auto results = L::evaluate_fractions(p, es, fractions, name, path);
    if (!fig.path.empty()) L::write_trajectory_figure(p, es, fig);
    if (!json_path.empty()) L::write_results_json(json_path, path, p, name, es.episodes, results);
    if (!csv_path.empty()) L::append_results_csv(csv_path, path, p, name, es.episodes, results);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_eval: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
