// Which checkpoints each test protocol takes (learner/eval_protocols.h).
#include "learner/eval_protocols.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace copo::learner {
namespace {

namespace fs = std::filesystem;

// A run directory with a final checkpoint at 30 iterations x 100 env steps, snapshots every 5
// iterations (one of them at the final's env steps), and a progress.csv whose episode reward
// peaks at iteration 12.
struct FakeRun {
  fs::path dir = fs::temp_directory_path() / ("eval_protocols_" + std::to_string(::getpid()));
  FakeRun() {
    fs::create_directories(dir / "snapshots");
    std::ofstream(dir / "checkpoint.bin") << "x";
    for (long it = 5; it <= 30; it += 5) {
      char name[48];
      std::snprintf(name, sizeof name, "checkpoint_%09ld.bin", it * 100);
      std::ofstream(dir / "snapshots" / name) << "x";
    }
    std::ofstream(dir / "snapshots" / "notes.txt") << "not a snapshot";
    std::ofstream csv(dir / "progress.csv");
    csv << "iteration,env_steps,episode_reward_mean\n";
    for (long it = 1; it <= 30; ++it)
      csv << it << ',' << it * 100 << ',' << -std::abs(it - 12) << '\n';
  }
  ~FakeRun() { fs::remove_all(dir); }
};

std::vector<long> steps(const std::vector<RunCheckpoint>& v) {
  std::vector<long> out;
  for (const auto& c : v) out.push_back(c.env_steps);
  return out;
}

TEST(EvalProtocols, ListsSnapshotsAndTheFinalByEnvSteps) {
  FakeRun run;
  const auto all = list_run_checkpoints(run.dir.string(), 3000);
  EXPECT_EQ(steps(all), (std::vector<long>{500, 1000, 1500, 2000, 2500, 3000}));
  EXPECT_TRUE(all.back().is_final);  // the snapshot at 3000 is the final, listed once
  EXPECT_EQ(fs::path(all.back().path).filename(), "checkpoint.bin");
  EXPECT_THROW(list_run_checkpoints((run.dir / "nothing").string(), 0), std::runtime_error);
}

TEST(EvalProtocols, LastThreeAndTheAuthorsSelection) {
  FakeRun run;
  const auto all = list_run_checkpoints(run.dir.string(), 3000);
  EXPECT_EQ(steps(select_last(all, 3)), (std::vector<long>{2000, 2500, 3000}));
  EXPECT_EQ(steps(select_last(all, 1)), (std::vector<long>{3000}));
  EXPECT_EQ(steps(select_last(all, 10)).size(), all.size());
  const ProgressTable progress = ProgressTable::read((run.dir / "progress.csv").string());
  // Reward over the 10 iterations up to each snapshot: iteration 15's window (6-15, around the
  // peak at 12) ranks first, then 20, 10, 25, 5; the final comes last whatever its reward.
  EXPECT_EQ(steps(select_authors(all, progress, 3, 10)),
            (std::vector<long>{1000, 1500, 2000, 3000}));
  EXPECT_EQ(steps(select_authors(all, progress, 5, 10)),
            (std::vector<long>{500, 1000, 1500, 2000, 2500, 3000}));
  // With a window of 1 the ranking is by each snapshot's own row: 10 and 15 are nearest the peak.
  EXPECT_EQ(steps(select_authors(all, progress, 2, 1)), (std::vector<long>{1000, 1500, 3000}));
}

}  // namespace
}  // namespace copo::learner
