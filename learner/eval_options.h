#pragma once
// copo_eval's command line (learner/copo_eval_main.cpp): what to evaluate, under which settings,
// and where the results go.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "learner/population_eval.h"

namespace copo::learner {

struct EvalOptions {
  std::string path;  // --checkpoint / --policy
  std::string scene, json_path, csv_path, log_level, label, run_dir, protocol_csv;
  std::vector<std::string> protocols = {"final", "last3", "authors"}, settings;
  std::vector<double> fractions = {0.0};  // --idm-fractions
  EvalSettings es;
  TrajectoryFigure fig;
  bool csv_header = false;
};

// Registers every flag of copo_eval on `app`, bound to `o`.
void add_eval_options(CLI::App& app, EvalOptions& o);

}  // namespace copo::learner
