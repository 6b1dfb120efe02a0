// The baselines' machinery: CL's curriculum, MFPO's and CCPPO's critic inputs.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "learner/local_trainer.h"
#include "train_test_config.h"

namespace copo::learner {
namespace {

TEST(Curriculum, StagesSwitchAtQuartersOfTheBudget) {
  EXPECT_EQ(curriculum_agents(40, 0, 1000), 10);
  EXPECT_EQ(curriculum_agents(40, 249, 1000), 10);
  EXPECT_EQ(curriculum_agents(40, 250, 1000), 20);
  EXPECT_EQ(curriculum_agents(40, 500, 1000), 30);
  EXPECT_EQ(curriculum_agents(40, 750, 1000), 40);
  EXPECT_EQ(curriculum_agents(40, 2000, 1000), 40);
  EXPECT_EQ(curriculum_agents(3, 0, 1000), 1);
}

TrainConfig small(Algorithm algo) {
  TrainConfig c = test::small_train_config("roundabout", 24, 80);
  c.algorithm = algo;
  return c;
}

// MFPO: the critic input of each transition is [own obs, mean obs and mean action of the other
// agents within 10 m at the same env step], recomputed here from the batch itself.
TEST(Mfpo, NeighbourFeaturesAreAlignedByStep) {
  const TrainConfig c = small(Algorithm::kMfpo);
  LocalTrainer trainer(c);
  Batch b;
  trainer.collector().collect(trainer.policy(), trainer.lcf(), b);
  const int d = b.obs_dim;
  ASSERT_EQ(b.critic_dim, 2 * d + 2);
  ASSERT_EQ(b.critic_obs.cols(), b.size());
  std::multimap<int, int> by_step;
  for (int i = 0; i < b.size(); ++i) by_step.insert({b.step_of[i], i});
  int with_neighbours = 0;
  for (int i = 0; i < b.size(); ++i) {
    ASSERT_EQ(b.critic_obs.col(i).head(d), b.obs.col(i));
    Vec<float> mean_obs = Vec<float>::Zero(d), mean_act = Vec<float>::Zero(2);
    int count = 0;
    auto [lo, hi] = by_step.equal_range(b.step_of[i]);
    for (auto it = lo; it != hi; ++it) {
      const int j = it->second;
      if (j == i) continue;
      if ((b.position.col(j) - b.position.col(i)).norm() > 10.0f) continue;
      mean_obs += b.obs.col(j);
      mean_act += b.actions.col(j);
      ++count;
    }
    if (count > 0) {
      mean_obs /= static_cast<float>(count);
      mean_act /= static_cast<float>(count);
      ++with_neighbours;
    }
    for (int k = 0; k < d; ++k)
      ASSERT_NEAR(b.critic_obs(d + k, i), mean_obs(k), 1e-5) << "transition " << i;
    ASSERT_NEAR(b.critic_obs(2 * d, i), mean_act(0), 1e-5);
    ASSERT_NEAR(b.critic_obs(2 * d + 1, i), mean_act(1), 1e-5);
  }
  EXPECT_GT(with_neighbours, b.size() / 4);
  // The policy sees its own observation only; the critic the wider input.
  EXPECT_EQ(trainer.policy().input_size(), d);
  EXPECT_EQ(trainer.value(0).input_size(), 2 * d + 2);
  EXPECT_NO_THROW(trainer.update(b));
}

// CCPPO: [own obs, then (obs, action) of the 4 nearest agents within 40 m, nearest first].
TEST(Ccppo, NearestNeighboursConcatenated) {
  LocalTrainer trainer(small(Algorithm::kCcppo));
  Batch b;
  trainer.collector().collect(trainer.policy(), trainer.lcf(), b);
  const int d = b.obs_dim;
  ASSERT_EQ(b.critic_dim, d + 4 * (d + 2));
  for (int i = 0; i < b.size(); i += 7) {
    std::vector<std::pair<float, int>> near;
    for (int j = 0; j < b.size(); ++j) {
      if (j == i || b.step_of[j] != b.step_of[i]) continue;
      const float dist = (b.position.col(j) - b.position.col(i)).norm();
      if (dist <= 40.0f) near.push_back({dist, j});
    }
    std::sort(near.begin(), near.end());
    for (int n = 0; n < 4; ++n) {
      const int off = d + n * (d + 2);
      if (n < static_cast<int>(near.size())) {
        ASSERT_EQ(b.critic_obs.col(i).segment(off, d), b.obs.col(near[n].second)) << "slot " << n;
        ASSERT_EQ(b.critic_obs(off + d, i), b.actions(0, near[n].second));
      } else {
        ASSERT_EQ(b.critic_obs.col(i).segment(off, d + 2).squaredNorm(), 0.0f);
      }
    }
  }
}

TEST(Cl, TrainerShrinksThePopulationEarlyOn) {
  TrainConfig c = small(Algorithm::kCl);
  c.max_env_steps = 800;
  LocalTrainer trainer(c);
  trainer.train_iteration();  // stage 1: 25 % of 24 agents
  Batch b;
  trainer.collector().collect(trainer.policy(), trainer.lcf(), b);
  std::set<sim::AgentId> first_step;
  for (int i = 0; i < b.size(); ++i)
    if (b.step_of[i] == 0) first_step.insert(b.agent_of[i]);
  EXPECT_LE(static_cast<int>(first_step.size()), 6);
}

}  // namespace
}  // namespace copo::learner
