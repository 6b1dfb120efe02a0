#pragma once
// Ended agents counted by how they ended: the one tally behind a scene's population counts, the
// rollout's training metrics, evaluation episodes, and the render and bench tools' summaries.
#include "sim/agent_state.h"

namespace copo::sim {

struct TerminationTally {
  long by[5] = {0, 0, 0, 0, 0};  // indexed by Termination; kNone is never counted

  void add(Termination t, long n = 1) {
    if (t != Termination::kNone) by[static_cast<int>(t)] += n;
  }
  long count(Termination t) const { return by[static_cast<int>(t)]; }
  long total() const { return by[1] + by[2] + by[3] + by[4]; }
  double rate(Termination t) const {
    const long n = total();
    return n > 0 ? static_cast<double>(count(t)) / n : 0.0;
  }
  long failures() const { return count(Termination::kCrash) + count(Termination::kOutOfRoad); }
  TerminationTally& operator+=(const TerminationTally& o) {
    for (int k = 1; k < 5; ++k) by[k] += o.by[k];
    return *this;
  }
  bool operator==(const TerminationTally&) const = default;
};

}  // namespace copo::sim
