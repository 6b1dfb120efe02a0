#pragma once
// Policy exports: what evaluation, pictures and fine-tuning from a population need (the policy,
// the LCF distribution, the configuration and the counters) without the value networks and the
// optimiser state that only resuming needs. A framed file ("COPOEXPT", format version, length,
// FNV-1a checksum; common/framed_file.h), written atomically. Tools that read a trained
// population take an export or a full checkpoint alike (load_trained_policy).
#include <string>
#include <vector>

#include "actor/train_config.h"
#include "common/nn/mlp.h"
#include "common/proto/checkpoint.pb.h"
#include "common/proto/policy_export.pb.h"
#include "common/rl/lcf.h"

namespace copo::learner {

inline constexpr uint32_t kPolicyExportFormat = 1;

// The export of a checkpoint; `source` names it (a file name) and `source_bytes` are its bytes,
// whose checksum the export keeps.
proto::PolicyExport export_policy(const proto::Checkpoint& ckpt, const std::string& source,
                                  const std::string& source_bytes);
// Throws CheckpointError naming the path when it cannot be written.
void write_policy_export(const std::string& path, const proto::PolicyExport& e);
// Throws CheckpointError naming the path and what is wrong.
proto::PolicyExport read_policy_export(const std::string& path);

// A trained population as the evaluation tools use it.
struct TrainedPolicy {
  TrainConfig config;  // the saved config (from_saved_proto), with any settings applied
  nn::Mlp<float> policy{{1, 1}};
  LcfDistribution lcf;
  long iteration = 0, env_steps = 0;
};

// An export or a checkpoint (told apart by the magic). `settings` ("key=value", as --set) are
// applied to the saved config, e.g. another agent count for evaluation. Throws CheckpointError
// naming the path when the file is not one of the two, is corrupt, or its policy does not fit
// its config; ConfigError for a bad setting.
TrainedPolicy load_trained_policy(const std::string& path,
                                  const std::vector<std::string>& settings = {});

}  // namespace copo::learner
