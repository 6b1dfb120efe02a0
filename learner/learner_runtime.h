#pragma once
// The distributed learner (copo_learner): publishes the policy, receives trajectory fragments
// from the actors over Fast DDS, passes each through the gate (run id, config digest, policy
// lag, sizes, finite numbers), trains on every batch of env steps (learner/batch_assembler.h)
// and publishes the new policy; writes the run directory like copo_train (learner/run_output.h).
// With max_policy_lag 0 it is the synchronous on-policy trainer of the paper: only fragments of
// the current policy are accepted, trained on in actor order, so that a run is reproducible from
// its seed (and equals copo_train when one actor samples the whole batch). It builds no scene.
#include <atomic>
#include <string>

#include "actor/train_config.h"
#include "common/dds/dds_node.h"
#include "learner/run_output.h"

namespace copo::learner {

struct LearnerSettings {
  std::string run_id = "run";
  std::string resume;  // a checkpoint to continue from
  RunOutputSettings output;
  int max_policy_lag = 4;  // 0: synchronous
  int sync_actors = 1;
  double actor_timeout_s = 3.0;
  long max_transitions = 200000;
  dds::DdsOptions dds;
};

class Learner {
 public:
  // `config` as the actors read it (its digest is theirs); `max_env_steps` may then differ.
  Learner(const LearnerSettings& settings, const TrainConfig& config, long max_env_steps);
  // Trains until the budget or a stop; writes the final checkpoint, tells the actors the run is
  // over and logs the accounting of every fragment received.
  void run();
  void stop() { stop_ = true; }

 private:
  LearnerSettings settings_;
  TrainConfig config_;
  uint64_t digest_;
  std::atomic<bool> stop_{false};
};

}  // namespace copo::learner
