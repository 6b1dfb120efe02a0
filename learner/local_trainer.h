#pragma once
// Single-process training (copo_train): a CopoTrainer that samples its own batches with a
// Sampler (the authors' layout, actor/sampler.h), the CL curriculum applied before each, and
// checkpoints that carry every scene's sampling state so that a resumed run continues
// bit for bit.
#include "actor/sampler.h"
#include "learner/copo_trainer.h"

namespace copo::learner {

class LocalTrainer : public CopoTrainer {
 public:
  explicit LocalTrainer(const TrainConfig& config);
  // Samples a batch with the current policy and trains on it.
  IterationStats train_iteration();
  Sampler& sampler() { return sampler_; }
  // The first scene's collector (tests sample from it directly).
  RolloutCollector& collector() { return sampler_.env(0); }

  proto::Checkpoint checkpoint() const override;
  // Also restores the sampling state; a checkpoint without one (the distributed learner's)
  // leaves the sampler where it is. Throws CheckpointError for another number of scenes.
  void restore(const proto::Checkpoint& ckpt) override;

 private:
  Sampler sampler_;
  Batch batch_;
};

}  // namespace copo::learner
