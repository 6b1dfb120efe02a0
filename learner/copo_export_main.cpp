// copo_export: a policy export (the policy, the LCF distribution and the config, checksummed and
// versioned; learner/policy_export.h) from a full checkpoint, for evaluation, pictures and
// results in git. --run-dir exports a run's checkpoint.bin to policy.bin and every
// snapshots/checkpoint_N.bin to snapshots/policy_N.bin. --import-weights makes an export of a
// policy trained elsewhere (learner/weights_import.h) under a config of ours.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "actor/experiment_config.h"
#include "learner/export_files.h"
#include "learner/export_options.h"
#include "learner/policy_export.h"
#include "sim/scene_catalog.h"

int main(int argc, char** argv) {
  namespace L = copo::learner;
  CLI::App app{"Export a trained policy (eval-only) from a checkpoint"};
  L::ExportOptions o;
  L::add_export_options(app, o);
  CLI11_PARSE(app, argc, argv);
  try {
    for (const std::string& name :
         o.list_scenes ? copo::sim::scene_names() : std::vector<std::string>{})
      std::printf("%s\n", name.c_str());
    if (o.list_scenes) return 0;
    if (!o.show.empty()) {
      const L::TrainedPolicy p = L::load_trained_policy(o.show);
      std::printf("%s", L::experiment_text(L::to_proto(p.config)).c_str());
      return 0;
    }
    if (!o.weights.empty()) {
      if (o.out.empty() || o.config.empty())
        throw std::runtime_error("--import-weights needs --config and --out");
      L::import_weights_file(o.weights, o.config, o.out, o.lcf_mean, o.lcf_std);
      return 0;
    }
    if (!o.checkpoint.empty()) {
      if (o.out.empty()) throw std::runtime_error("--checkpoint needs --out");
      L::export_checkpoint(o.checkpoint, o.out);
      return 0;
    }
    if (o.run_dir.empty()) throw std::runtime_error("give --checkpoint and --out, or --run-dir");
    L::export_run_dir(o.run_dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_export: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
