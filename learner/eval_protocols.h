#pragma once
// Which checkpoints of a run a test figure comes from (issue 16's three protocols):
//   final   the final checkpoint;
//   last3   the mean of the last three checkpoints (snapshots and the final, by env steps);
//   authors the authors' selection: the 5 snapshots with the highest training episode reward
//           (progress.csv's episode_reward_mean, averaged over the `window` iterations up to the
//           snapshot) plus the final checkpoint, each evaluated, the best reported. The authors
//           kept a checkpoint every 10 iterations: train with --snapshot-every 10 x the batch.
#include <string>
#include <vector>

#include "learner/progress_curves.h"

namespace copo::learner {

struct RunCheckpoint {
  std::string path;
  long env_steps = 0;
  bool is_final = false;
};

// RUN_DIR/checkpoint.bin, or else its export RUN_DIR/policy.bin; throws std::runtime_error
// naming the directory when it has neither.
std::string run_final_file(const std::string& run_dir);

// The final file (`final_env_steps` env steps) and RUN_DIR/snapshots/checkpoint_*.bin or their
// exports policy_*.bin, ordered by env steps; a snapshot at the final's env steps is the final.
std::vector<RunCheckpoint> list_run_checkpoints(const std::string& run_dir, long final_env_steps);

// The last `n` (fewer when the run has fewer).
std::vector<RunCheckpoint> select_last(const std::vector<RunCheckpoint>& all, int n);

// The `top` snapshots by training episode reward, then the final. Snapshots whose env steps
// have no progress.csv row are skipped.
std::vector<RunCheckpoint> select_authors(const std::vector<RunCheckpoint>& all,
                                          const ProgressTable& progress, int top = 5,
                                          int window = 10);

}  // namespace copo::learner
