#include "learner/export_files.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "actor/experiment_config.h"
#include "common/framed_file.h"
#include "learner/checkpoint.h"
#include "learner/policy_export.h"
#include "learner/weights_import.h"
#include "sim/scene.h"

namespace copo::learner {

namespace fs = std::filesystem;

void export_checkpoint(const std::string& from, const std::string& to) {
  const std::string bytes = read_whole_file(from, "checkpoint");
  const proto::Checkpoint ckpt = parse_checkpoint_bytes(bytes, from);
  const std::string name = fs::path(from).filename();
  write_policy_export(to, export_policy(ckpt, name, bytes));
  load_trained_policy(to);  // the export reads back and fits its config
  std::printf("%s -> %s (%ld env steps, %ju bytes)\n", from.c_str(), to.c_str(),
              static_cast<long>(ckpt.env_steps()), static_cast<uintmax_t>(fs::file_size(to)));
}

void export_run_dir(const std::string& run_dir) {
  export_checkpoint(run_dir + "/checkpoint.bin", run_dir + "/policy.bin");
  if (!fs::is_directory(run_dir + "/snapshots")) return;
  for (const auto& e : fs::directory_iterator(run_dir + "/snapshots")) {
    const std::string name = e.path().filename();
    if (name.rfind("checkpoint_", 0) != 0 || e.path().extension() != ".bin") continue;
    export_checkpoint(e.path(), (e.path().parent_path() / ("policy_" + name.substr(11))).string());
  }
}

void import_weights_file(const std::string& weights, const std::string& config,
                         const std::string& out, double lcf_mean, double lcf_std) {
  const TrainConfig tc = load_experiment_file(config);
  const std::string staged = out + ".importing";
  write_policy_export(
      staged, import_policy(to_proto(tc), read_weights_text(weights), lcf_mean, lcf_std, weights));
  TrainedPolicy p;
  try {
    p = load_trained_policy(staged);
    const int obs = sim::Scene(p.config.scene).obs_dim() + (p.config.uses_lcf() ? 1 : 0);
    if (p.policy.input_size() != obs)
      throw std::runtime_error(
          weights + ": the policy takes " + std::to_string(p.policy.input_size()) + " inputs, " +
          p.config.scene.scene + " under " + config + " gives " + std::to_string(obs));
  } catch (...) {
    fs::remove(staged);
    throw;
  }
  fs::rename(staged, out);
  std::printf("%s -> %s (%s on %s, LCF %.1f ± %.1f deg)\n", weights.c_str(), out.c_str(),
              algorithm_name(p.config.algorithm), p.config.scene.scene.c_str(),
              p.lcf.mean_degrees(), p.lcf.stddev_degrees());
}

}  // namespace copo::learner
