#pragma once
// progress.csv and the one-line progress report, shared by copo_train and copo_learner so that
// every run directory has the same columns (the plotting and report tools read them).
#include <cstdint>
#include <fstream>
#include <string>

#include "learner/copo_trainer.h"

namespace copo::learner {

// What a single-process run leaves at 0: the distributed learner's own accounting.
struct ProgressExtras {
  double env_steps_per_s = 0;  // since this process started
  double elapsed_s = 0;
  long max_env_steps = 0;
  int num_agents = 0;                // agents per scene for this batch (CL: the curriculum stage)
  long fragments = 0, rejected = 0;  // totals so far
  int actors_alive = 0;
  double policy_lag = 0;  // mean versions behind over this batch's fragments
  // Seconds of this iteration the learner waited for fragments (the rest it was busy: the
  // update, assembling the batch, publishing, checkpoints). copo_train: 0, it samples itself.
  double idle_s = 0;
  // The rest of the iteration's wall-clock (-1: sampling plus update, copo_train's case).
  double busy_s = -1;
  double actor_busy_fraction = 0;  // mean over the alive actors, from their heartbeats
};

class ProgressLog {
 public:
  // Appends when `append` and the file exists (a resumed run); else starts it with a header.
  ProgressLog(const std::string& path, bool append);
  void row(const IterationStats& s, const ProgressExtras& x);

 private:
  std::string path_;
  std::ofstream out_;
};

// "iter 12 | env 2400/100000 | success 0.41 ... | ETA 1h02m"
std::string progress_line(const IterationStats& s, const ProgressExtras& x, bool distributed);
std::string clock_text(double seconds);
// FNV-1a of the policy's parameters: runs that should be identical print the same digest.
uint64_t parameter_digest(const nn::Mlp<float>& net);

}  // namespace copo::learner
