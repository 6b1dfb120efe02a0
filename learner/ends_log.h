#pragma once
// ends_by_source.csv: how the lives of each iteration's batch ended, per source (the scene index
// under copo_train, the actor id under copo_learner), one row per source per iteration. Its
// per-iteration sums are progress.csv's agents_ended and rates; the split is what tells one
// scene's or actor's trouble (a pile-up, a bad respawn) from the policy's.
#include <fstream>
#include <string>

#include "learner/copo_trainer.h"

namespace copo::learner {

class EndsLog {
 public:
  // Appends when `append` and the file exists (a resumed run); else starts it with a header.
  // Throws std::runtime_error naming the file when it cannot be written or has other columns.
  EndsLog(const std::string& path, bool append);
  void rows(const IterationStats& s);
  static const char* header();

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace copo::learner
