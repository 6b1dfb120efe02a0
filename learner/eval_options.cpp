#include "learner/eval_options.h"

namespace copo::learner {

void add_eval_options(CLI::App& app, EvalOptions& o) {
  auto* file_opt = app.add_option("--checkpoint,--policy", o.path,
                                  "a run's policy export (policy.bin) or checkpoint.bin");
  app.add_option("--run-dir", o.run_dir, "a run directory: evaluate its files under --protocols")
      ->excludes(file_opt);
  app.add_option("--protocols", o.protocols,
                 "with --run-dir: final, last3 (mean of the last three), authors (best of the "
                 "top 5 snapshots by training reward plus the final, with the final LCF)")
      ->delimiter(',')
      ->check(CLI::IsMember({"final", "last3", "authors"}));
  app.add_option("--protocol-csv", o.protocol_csv, "with --run-dir: append a row per protocol");
  app.add_option("--scene", o.scene, "the scene (checked against the run's)");
  app.add_option("--episodes", o.es.episodes, "episodes per setting")->check(CLI::Range(1, 100000));
  app.add_option("--idm-fraction,--idm-fractions", o.fractions,
                 "shares of vehicles driven by the rule-based driver, e.g. 0,0.25,0.5,0.75")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 0.95));
  app.add_option("--num-agents", o.es.num_agents, "vehicles per scene (default: the run's)");
  app.add_option("--set", o.settings, "a config field key=value for the evaluation (repeatable)");
  app.add_option("--seed", o.es.seed, "evaluation seed (episode seeds differ from training's)");
  app.add_option("--label", o.label, "the algorithm's name in tables (default: the run's)");
  app.add_option("--json", o.json_path, "write the results as JSON here");
  app.add_option("--csv", o.csv_path, "append one CSV row per setting here (header if new)");
  app.add_option("--trajectory", o.fig.path, "also write a trajectory figure (PNG) of one episode");
  app.add_option("--at", o.fig.at, "the figure's centre step")->check(CLI::PositiveNumber);
  app.add_option("--window", o.fig.window, "steps before and after")->check(CLI::Range(1, 500));
  app.add_option("--width", o.fig.width, "figure width in pixels")->check(CLI::Range(200, 8000));
  app.add_option("--log-level", o.log_level, "log level");
  app.add_flag("--csv-header", o.csv_header,
               "print the columns of --csv and exit (scripts keeping older files check them)");
}

}  // namespace copo::learner
