#pragma once
// The policy exports copo_export writes (learner/copo_export_main.cpp), each checked by reading
// it back, with one line printed per file written.
#include <string>

namespace copo::learner {

// The export of checkpoint `from` at `to`.
void export_checkpoint(const std::string& from, const std::string& to);

// A run directory's checkpoint.bin to policy.bin, and every snapshots/checkpoint_N.bin to
// snapshots/policy_N.bin.
void export_run_dir(const std::string& run_dir);

// The export at `out` of the weights file `weights` (learner/weights_import.h) under the
// experiment config file `config`, with the LCF distribution (`lcf_mean`, `lcf_std`; u units).
// Written beside `out` and checked there (it reads back, fits its config and the scene's
// observations) before it replaces anything at `out`.
void import_weights_file(const std::string& weights, const std::string& config,
                         const std::string& out, double lcf_mean, double lcf_std);

}  // namespace copo::learner
