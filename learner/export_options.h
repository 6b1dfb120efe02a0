#pragma once
// copo_export's command line (learner/copo_export_main.cpp): what it was asked to do and the
// flags that ask it.
#include <CLI/CLI.hpp>
#include <string>

namespace copo::learner {

struct ExportOptions {
  std::string checkpoint, out, run_dir, show;
  std::string weights, config;  // --import-weights and the config it runs under
  double lcf_mean = 0.0, lcf_std = 0.1;
  bool list_scenes = false;
};

// Registers every flag of copo_export on `app`, bound to `o`.
void add_export_options(CLI::App& app, ExportOptions& o);

}  // namespace copo::learner
