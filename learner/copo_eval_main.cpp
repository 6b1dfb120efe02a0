// copo_eval: evaluates a trained population from its export or checkpoint (the seed paper's
// protocol: stochastic actions, LCF drawn from the learned distribution, 20 episodes),
// optionally with a share of the vehicles driven by the rule-based driver (generalisation, seed
// appendix F). Prints mean ± std over episodes; --json / --csv write them. With --run-dir it
// applies the test-figure protocols (final, last3, authors) to a run's files instead.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "common/logging.h"
#include "learner/eval_options.h"
#include "learner/gemm_threads.h"
#include "learner/population_eval.h"

int main(int argc, char** argv) {
  namespace L = copo::learner;
  CLI::App app{"Evaluate a trained population from its export or checkpoint"};
  L::EvalOptions o;
  L::add_eval_options(app, o);
  CLI11_PARSE(app, argc, argv);
  if (o.csv_header) {
    std::fputs(L::kEvaluationCsvHeader, stdout);
    return 0;
  }
  try {
    copo::init_logging(o.log_level);
    if (o.path.empty() && o.run_dir.empty())
      throw std::runtime_error("give --checkpoint or --run-dir");
    L::use_gemm_threads(1);  // one scene's agents per pass: one thread is fastest
    o.es.idm_fraction = o.fractions.front();
    if (!o.run_dir.empty()) {
      L::TrainConfig c;
      const auto rows = L::evaluate_run(o.run_dir, o.protocols, o.es, o.settings, o.label, &c);
      const std::string name = o.label.empty() ? L::algorithm_name(c.algorithm) : o.label;
      if (!o.protocol_csv.empty())
        L::append_protocol_csv(o.protocol_csv, o.run_dir, name, c.scene.scene, o.es.episodes, rows);
      return 0;
    }
    const L::TrainedPolicy p = L::load_trained_policy(o.path, o.settings);
    if (!o.scene.empty() && o.scene != p.config.scene.scene)
      throw std::runtime_error(o.path + " was trained on " + p.config.scene.scene + ", not on " +
                               o.scene);
    const std::string name = o.label.empty() ? L::algorithm_name(p.config.algorithm) : o.label;
    const auto results = L::evaluate_fractions(p, o.es, o.fractions, name, o.path);
    if (!o.fig.path.empty()) L::write_trajectory_figure(p, o.es, o.fig);
    if (!o.json_path.empty())
      L::write_results_json(o.json_path, o.path, p, name, o.es.episodes, results);
    if (!o.csv_path.empty())
      L::append_results_csv(o.csv_path, o.path, p, name, o.es.episodes, results);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_eval: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
