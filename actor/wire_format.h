#pragma once
// Conversions between the DDS wire types (idl/copo.idl) and the learner's in-memory data: a
// collector's Batch <-> TrajectoryFragment, the policy network + LCF <-> PolicyUpdate. The
// receiving side validates everything (schema version, sizes, finite numbers) and names what is
// wrong; a hostile or malformed sample never reaches training.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "actor/rollout.h"
#include "actor/train_config.h"
#include "common/nn/mlp.h"
#include "common/rl/lcf.h"
#include "idl/copo.h"

namespace copo::learner {

class WireError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FragmentHeader {
  std::string run_id;
  int actor_id = 0;
  uint64_t sequence_number = 0;
  uint64_t policy_version = 0;
  std::string scene;
  uint64_t config_digest = 0;
  uint64_t incarnation = 0;
};

// FNV-1a over the serialised experiment config: actors and learner compare it.
uint64_t config_digest(const TrainConfig& c);

wire::TrajectoryFragment to_fragment(const Batch& b, const FragmentHeader& h);
// Throws WireError naming the actor, the sequence number and the inconsistent field.
Batch from_fragment(const wire::TrajectoryFragment& f);

wire::PolicyUpdate to_policy_update(const nn::Mlp<float>& policy, const LcfDistribution& lcf,
                                    uint64_t version, const std::string& run_id,
                                    int curriculum_stage, int num_agents, uint64_t digest);
// Checks the layer shapes against `policy` and every weight for finiteness before copying.
void apply_policy_update(const wire::PolicyUpdate& u, nn::Mlp<float>& policy, LcfDistribution& lcf);

}  // namespace copo::learner
