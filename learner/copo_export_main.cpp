// copo_export: a policy export (the policy, the LCF distribution and the config, checksummed and
// versioned; learner/policy_export.h) from a full checkpoint, for evaluation, pictures and
// results in git. --run-dir exports a run's checkpoint.bin to policy.bin and every
// snapshots/checkpoint_N.bin to snapshots/policy_N.bin. --import-weights makes an export of a
// policy trained elsewhere (learner/weights_import.h) under a config of ours.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "actor/experiment_config.h"
#include "common/framed_file.h"
#include "learner/checkpoint.h"
#include "learner/policy_export.h"
#include "learner/weights_import.h"
#include "sim/scene.h"
#include "sim/scene_catalog.h"

namespace {

void export_one(const std::string& from, const std::string& to) {
  namespace L = copo::learner;
  const std::string bytes = copo::read_whole_file(from, "checkpoint");
  const copo::proto::Checkpoint ckpt = L::parse_checkpoint_bytes(bytes, from);
  const std::string name = std::filesystem::path(from).filename();
  L::write_policy_export(to, L::export_policy(ckpt, name, bytes));
  L::load_trained_policy(to);  // the export reads back and fits its config
  std::printf("%s -> %s (%ld env steps, %ju bytes)\n", from.c_str(), to.c_str(),
              static_cast<long>(ckpt.env_steps()),
              static_cast<uintmax_t>(std::filesystem::file_size(to)));
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  namespace L = copo::learner;
  CLI::App app{"Export a trained policy (eval-only) from a checkpoint"};
  std::string checkpoint, out, run_dir, show;
  auto* c = app.add_option("--checkpoint", checkpoint, "a checkpoint.bin");
  app.add_option("--show-config", show,
                 "print the config that an export or a checkpoint was trained with, and exit");
  app.add_option("--out", out, "the export to write (with --checkpoint)");
  app.add_option("--run-dir", run_dir, "export a run directory's checkpoint and snapshots")
      ->excludes(c);
  std::string weights, config;
  double lcf_mean = 0.0, lcf_std = 0.1;
  auto* w = app.add_option("--import-weights", weights,
                           "a weights file (deploy/import_authors_policy.py) to export with "
                           "--config, --out and the LCF")
                ->excludes(c);
  app.add_option("--config", config, "with --import-weights: the experiment config it runs under")
      ->needs(w);
  app.add_option("--lcf-mean", lcf_mean, "with --import-weights: the LCF mean (u, degrees / 90)")
      ->needs(w);
  app.add_option("--lcf-std", lcf_std, "with --import-weights: the LCF stddev (u)")->needs(w);
  bool list_scenes = false;
  app.add_flag("--list-scenes", list_scenes, "print the registered scenes' names, and exit");
  CLI11_PARSE(app, argc, argv);
  try {
    for (const std::string& name :
         list_scenes ? copo::sim::scene_names() : std::vector<std::string>{})
      std::printf("%s\n", name.c_str());
    if (list_scenes) return 0;
    if (!show.empty()) {
      const L::TrainedPolicy p = L::load_trained_policy(show);
      std::printf("%s", L::experiment_text(L::to_proto(p.config)).c_str());
      return 0;
    }
    if (!weights.empty()) {
      if (out.empty() || config.empty())
        throw std::runtime_error("--import-weights needs --config and --out");
      const L::TrainConfig tc = L::load_experiment_file(config);
      // Written beside `out` and checked there (it reads back, fits its config and the scene's
      // observations) before it replaces anything at `out`.
      const std::string staged = out + ".importing";
      L::write_policy_export(
          staged, L::import_policy(L::to_proto(tc), L::read_weights_text(weights), lcf_mean,
                                   lcf_std, weights));
      L::TrainedPolicy p;
      try {
        p = L::load_trained_policy(staged);
        const int obs = copo::sim::Scene(p.config.scene).obs_dim() + (p.config.uses_lcf() ? 1 : 0);
        if (p.policy.input_size() != obs)
          throw std::runtime_error(weights + ": the policy takes " +
                                   std::to_string(p.policy.input_size()) + " inputs, " +
                                   p.config.scene.scene + " under " + config + " gives " +
                                   std::to_string(obs));
      } catch (...) {
        fs::remove(staged);
        throw;
      }
      fs::rename(staged, out);
      std::printf("%s -> %s (%s on %s, LCF %.1f ± %.1f deg)\n", weights.c_str(), out.c_str(),
                  L::algorithm_name(p.config.algorithm), p.config.scene.scene.c_str(),
                  p.lcf.mean_degrees(), p.lcf.stddev_degrees());
      return 0;
    }
    if (!checkpoint.empty()) {
      if (out.empty()) throw std::runtime_error("--checkpoint needs --out");
      export_one(checkpoint, out);
      return 0;
    }
    if (run_dir.empty()) throw std::runtime_error("give --checkpoint and --out, or --run-dir");
    export_one(run_dir + "/checkpoint.bin", run_dir + "/policy.bin");
    if (!fs::is_directory(run_dir + "/snapshots")) return 0;
    for (const auto& e : fs::directory_iterator(run_dir + "/snapshots")) {
      const std::string name = e.path().filename();
      if (name.rfind("checkpoint_", 0) != 0 || e.path().extension() != ".bin") continue;
      export_one(e.path(), (e.path().parent_path() / ("policy_" + name.substr(11))).string());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_export: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
