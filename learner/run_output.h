#pragma once
// What every training process leaves in its run directory, written in one place for copo_train
// and copo_learner: a progress.csv row, ends_by_source.csv rows and a printed line per
// iteration, a checkpoint every N iterations and at the end, snapshots every N env steps.
#include <chrono>
#include <string>

#include "learner/copo_trainer.h"
#include "learner/ends_log.h"
#include "learner/progress_log.h"
#include "learner/snapshots.h"

namespace copo::learner {

struct RunOutputSettings {
  std::string run_dir = "runs/train";
  int checkpoint_every = 10;  // iterations
  SnapshotSchedule snapshots;
  bool resumed = false;      // append to progress.csv
  bool distributed = false;  // the progress line's distributed fields
};

// The run's first log lines: algorithm, scene, sizes, budget, layout, threads, matmul backend.
void log_run_start(const CopoTrainer& trainer, int gemm_threads, const std::string& run_dir);

class RunOutput {
 public:
  // Creates the run directory; the clock and the env-step rate start here, at `trainer`'s count.
  RunOutput(const RunOutputSettings& settings, const CopoTrainer& trainer);
  // After an iteration that began at `env_steps_before`: fills the elapsed time, the rate and the
  // budget into `x`, then writes the row, the line, and a due checkpoint or snapshot.
  void iteration(const CopoTrainer& trainer, const IterationStats& s, ProgressExtras x,
                 long env_steps_before);
  // The checkpoint at the end of a run (or a stop), logged.
  void final_checkpoint(const CopoTrainer& trainer);
  const std::string& checkpoint_path() const { return checkpoint_path_; }

 private:
  RunOutputSettings settings_;
  std::string checkpoint_path_;
  ProgressLog progress_;
  EndsLog ends_;
  std::chrono::steady_clock::time_point start_;
  long start_steps_;
};

}  // namespace copo::learner
