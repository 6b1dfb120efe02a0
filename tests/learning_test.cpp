// Learning test (ctest label "long", not in the default test command): on a small Intersection,
// IPO and CoPO raise the success rate well above a random policy's within a small budget.
#include <gtest/gtest.h>

#include "learner/local_trainer.h"

namespace copo::learner {
namespace {

TrainConfig small_intersection(Algorithm algo) {
  TrainConfig c;
  c.scene.scene = "intersection";
  c.scene.num_agents = 10;
  c.scene = sim::resolve_scene_config(c.scene);
  c.algorithm = algo;
  c.seed = 3;
  c.env_steps_per_batch = 1024;
  c.num_envs = 1;  // one scene, the batch's steps consecutive
  c.fragment_length = 0;
  c.max_env_steps = 40 * 1024;
  return c;
}

double success_over_last(LocalTrainer& t, int iterations, int last) {
  long ended = 0, success = 0;
  for (int i = 0; i < iterations; ++i) {
    const IterationStats s = t.train_iteration();
    if (i >= iterations - last) {
      ended += s.metrics.ended.total();
      success += s.metrics.ended.count(sim::Termination::kSuccess);
    }
  }
  return ended > 0 ? double(success) / ended : 0.0;
}

class Learning : public ::testing::TestWithParam<Algorithm> {};

TEST_P(Learning, SuccessRisesAboveRandom) {
  LocalTrainer trainer(small_intersection(GetParam()));
  // The untrained policy (near-random actions around 0) almost never arrives.
  const double before = success_over_last(trainer, 1, 1);
  const double after = success_over_last(trainer, 39, 5);
  EXPECT_LT(before, 0.05);
  EXPECT_GT(after, 0.25) << algorithm_name(GetParam()) << ": success " << after;
}

INSTANTIATE_TEST_SUITE_P(IpoAndCopo, Learning, ::testing::Values(Algorithm::kIpo, Algorithm::kCopo),
                         [](const auto& info) { return std::string(algorithm_name(info.param)); });

}  // namespace
}  // namespace copo::learner
