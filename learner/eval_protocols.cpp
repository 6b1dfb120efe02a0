#include "learner/eval_protocols.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace copo::learner {

std::vector<RunCheckpoint> list_run_checkpoints(const std::string& run_dir, long final_env_steps) {
  namespace fs = std::filesystem;
  const std::string final_path = run_dir + "/checkpoint.bin";
  if (!fs::exists(final_path))
    throw std::runtime_error(run_dir + ": no checkpoint.bin (not a run directory?)");
  std::vector<RunCheckpoint> out{{final_path, final_env_steps, true}};
  const fs::path snaps = fs::path(run_dir) / "snapshots";
  if (fs::is_directory(snaps)) {
    for (const auto& e : fs::directory_iterator(snaps)) {
      const std::string name = e.path().filename().string();
      long steps = -1;
      char tail = 0;
      if (std::sscanf(name.c_str(), "checkpoint_%ld.bi%c", &steps, &tail) != 2 || tail != 'n' ||
          steps < 0)
        continue;
      if (steps == final_env_steps) continue;
      out.push_back({e.path().string(), steps, false});
    }
  }
  std::sort(out.begin(), out.end(), [](const RunCheckpoint& a, const RunCheckpoint& b) {
    return a.env_steps < b.env_steps;
  });
  return out;
}

std::vector<RunCheckpoint> select_last(const std::vector<RunCheckpoint>& all, int n) {
  const size_t k = std::min(all.size(), static_cast<size_t>(std::max(0, n)));
  return {all.end() - static_cast<long>(k), all.end()};
}

std::vector<RunCheckpoint> select_authors(const std::vector<RunCheckpoint>& all,
                                          const ProgressTable& progress, int top, int window) {
  const std::vector<double> steps = progress.values("env_steps");
  const std::vector<double> reward = progress.values("episode_reward_mean");
  std::vector<std::pair<double, RunCheckpoint>> ranked;
  const RunCheckpoint* last = nullptr;
  for (const RunCheckpoint& c : all) {
    if (c.is_final) {
      last = &c;
      continue;
    }
    const auto it = std::find(steps.begin(), steps.end(), static_cast<double>(c.env_steps));
    if (it == steps.end()) continue;
    const long row = it - steps.begin();
    const long from = std::max(0L, row - window + 1);
    double sum = 0;
    for (long r = from; r <= row; ++r) sum += reward[r];
    ranked.push_back({sum / double(row - from + 1), c});
  }
  // Highest reward first; ties to the later checkpoint.
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second.env_steps > b.second.env_steps;
  });
  std::vector<RunCheckpoint> out;
  for (size_t k = 0; k < ranked.size() && static_cast<int>(k) < top; ++k)
    out.push_back(ranked[k].second);
  std::sort(out.begin(), out.end(), [](const RunCheckpoint& a, const RunCheckpoint& b) {
    return a.env_steps < b.env_steps;
  });
  if (last) out.push_back(*last);
  return out;
}

}  // namespace copo::learner
