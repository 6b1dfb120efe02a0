#pragma once
// The small training configs of the learner-side unit tests: one scene of `agents` vehicles
// (-1: the scene's default), batches of `batch` consecutive env steps from one scene, no
// fragments, small networks. A test sets what else it needs on the result.
#include <string>

#include "actor/train_config.h"
#include "sim/scene_config.h"

namespace copo::learner::test {

inline TrainConfig small_train_config(const std::string& scene, int agents, int batch,
                                      int hidden = 16) {
  TrainConfig c;
  c.scene.scene = scene;
  c.scene.num_agents = agents;
  c.scene = sim::resolve_scene_config(c.scene);
  c.env_steps_per_batch = batch;
  c.num_envs = 1;  // one scene, the batch's steps consecutive
  c.fragment_length = 0;
  c.hidden = hidden;
  return c;
}

}  // namespace copo::learner::test
