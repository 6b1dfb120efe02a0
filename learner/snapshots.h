#pragma once
// Snapshots: copies of the checkpoint kept every N env steps under RUN_DIR/snapshots/, so a run
// can be evaluated over its training (the final checkpoint alone may sit at a bad moment, e.g.
// while the LCF wanders). The names sort by env steps.
#include <cstdio>
#include <filesystem>
#include <string>

#include "learner/checkpoint.h"

namespace copo::learner {

struct SnapshotSchedule {
  long every = 0;  // env steps between snapshots; 0 keeps none

  // True when an iteration that took the run from `before` to `after` env steps crossed a
  // multiple of `every` (one snapshot however many multiples a large batch crossed).
  bool due(long before, long after) const {
    return every > 0 && after > before && after / every > before / every;
  }
};

// RUN_DIR/snapshots/checkpoint_000200704.bin for a checkpoint at 200,704 env steps.
inline std::string snapshot_path(const std::string& run_dir, long env_steps) {
  char name[48];
  std::snprintf(name, sizeof name, "checkpoint_%09ld.bin", env_steps);
  return run_dir + "/snapshots/" + name;
}

// After an iteration that started at `before` env steps: writes the trainer's checkpoint as a
// snapshot (atomically, like every checkpoint) when one is due. Returns whether it wrote one.
template <class Trainer>
bool write_snapshot_if_due(const SnapshotSchedule& schedule, const std::string& run_dir,
                           long before, const Trainer& trainer) {
  if (!schedule.due(before, trainer.env_steps())) return false;
  std::filesystem::create_directories(run_dir + "/snapshots");
  write_checkpoint_file(snapshot_path(run_dir, trainer.env_steps()), trainer.checkpoint());
  return true;
}

}  // namespace copo::learner
