#include "learner/eval_protocols.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace copo::learner {

std::string run_final_file(const std::string& run_dir) {
  namespace fs = std::filesystem;
  for (const char* name : {"/checkpoint.bin", "/policy.bin"})
    if (fs::exists(run_dir + name)) return run_dir + name;
  throw std::runtime_error(run_dir +
                           ": neither checkpoint.bin nor policy.bin (not a run directory?)");
}

std::vector<RunCheckpoint> list_run_checkpoints(const std::string& run_dir, long final_env_steps) {
  namespace fs = std::filesystem;
  std::vector<RunCheckpoint> out{{run_final_file(run_dir), final_env_steps, true}};
  const fs::path snaps = fs::path(run_dir) / "snapshots";
  std::vector<std::string> names;
  if (fs::is_directory(snaps))
    for (const auto& e : fs::directory_iterator(snaps)) names.push_back(e.path().filename());
  // Checkpoints before exports, so that a snapshot kept in both forms is taken once.
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    long steps = -1;
    char tail = 0;
    if ((std::sscanf(name.c_str(), "checkpoint_%ld.bi%c", &steps, &tail) != 2 &&
         std::sscanf(name.c_str(), "policy_%ld.bi%c", &steps, &tail) != 2) ||
        tail != 'n' || steps < 0)
      continue;
    const bool seen = std::any_of(out.begin(), out.end(),
                                  [&](const RunCheckpoint& c) { return c.env_steps == steps; });
    if (steps == final_env_steps || seen) continue;
    out.push_back({(snaps / name).string(), steps, false});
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
