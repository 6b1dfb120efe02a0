// The neighbourhood reward's two rules: hand-made cases, and random steps against a brute-force
// reference that builds each agent's neighbour set by id.
#include "actor/neighbourhood_reward.h"

#include <gtest/gtest.h>

#include <set>

#include "actor/experiment_config.h"
#include "common/config/config_error.h"
#include "common/random.h"

namespace copo::learner {
namespace {

sim::AgentStep agent(int id, double x, double y, float reward, bool done, bool spawned) {
  sim::AgentStep a;
  a.id = id;
  a.info.x = x;
  a.info.y = y;
  a.reward = reward;
  a.done = done;
  a.spawned = spawned;
  return a;
}

TEST(NeighbourhoodReward, TheTwoRulesDifferOnEndingAgentsAndNewborns) {
  sim::StepResult s;
  s.agents = {agent(0, 0, 0, 1.0f, false, false),   // acts, stays
              agent(1, 3, 0, 4.0f, false, false),   // acts, stays, neighbour of 0
              agent(2, 0, 4, 10.0f, true, false),   // succeeds now, neighbour of 0 and 1
              agent(3, 50, 0, 2.0f, false, false),  // far from everyone
              agent(4, 0, -3, 0.0f, false, true)};  // spawned this step near 0
  const auto acted = neighbourhood_rewards(s, 10.0, NeighbourhoodRule::kActed);
  ASSERT_EQ(acted.size(), 4u);                    // the agents that acted, in order
  EXPECT_FLOAT_EQ(acted[0], (4.0f + 10.0f) / 2);  // 1 and 2; the newborn does not count
  EXPECT_FLOAT_EQ(acted[1], (1.0f + 10.0f) / 2);  // 0 and 2 (distance 5); 4 is 5.83 away
  EXPECT_FLOAT_EQ(acted[2], (1.0f + 4.0f) / 2);
  EXPECT_FLOAT_EQ(acted[3], 0.0f);
  const auto active = neighbourhood_rewards(s, 10.0, NeighbourhoodRule::kActiveAfterStep);
  ASSERT_EQ(active.size(), 4u);
  EXPECT_FLOAT_EQ(active[0], (4.0f + 0.0f) / 2);  // 1 and the newborn (reward 0); not 2
  EXPECT_FLOAT_EQ(active[1], (1.0f + 0.0f) / 2);  // 0 and the newborn
  EXPECT_FLOAT_EQ(active[2], 0.0f);               // ends now: r^N = 0
  EXPECT_FLOAT_EQ(active[3], 0.0f);
  EXPECT_EQ(parse_neighbourhood_rule("acted"), NeighbourhoodRule::kActed);
  EXPECT_THROW(parse_neighbourhood_rule("all"), std::invalid_argument);
  // In a config: the authors' rule by default, "acted" by name, anything else refused by field.
  const std::string base = "scene { name: \"intersection\" }\nalgorithm: \"copo\"\n";
  EXPECT_EQ(parse_experiment_text(base, "x").neighbourhood, "active_after_step");
  EXPECT_EQ(parse_experiment_text(base + "neighbourhood: \"acted\"\n", "x").neighbourhood, "acted");
  try {
    parse_experiment_text(base + "neighbourhood: \"all\"\n", "cfg.pbtxt");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("neighbourhood"), std::string::npos) << e.what();
  }
}

TEST(NeighbourhoodReward, MatchesABruteForceReferenceOnRandomSteps) {
  Rng rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    sim::StepResult s;
    const int n = 1 + static_cast<int>(rng.uniform_int(30));
    for (int i = 0; i < n; ++i)
      s.agents.push_back(agent(i, 40 * rng.uniform(), 40 * rng.uniform(),
                               static_cast<float>(rng.normal()), rng.uniform() < 0.2,
                               rng.uniform() < 0.15));
    for (auto& a : s.agents)
      if (a.spawned) a.done = false, a.reward = 0.0f;
    for (const auto rule : {NeighbourhoodRule::kActed, NeighbourhoodRule::kActiveAfterStep}) {
      const bool active = rule == NeighbourhoodRule::kActiveAfterStep;
      std::set<int> members;  // ids that may be neighbours
      for (const auto& b : s.agents)
        if (active ? !b.done : !b.spawned) members.insert(b.id);
      const auto got = neighbourhood_rewards(s, 12.0, rule);
      size_t k = 0;
      for (const auto& a : s.agents) {
        if (a.spawned) continue;
        double sum = 0;
        int count = 0;
        for (int id : members) {
          const auto& b = s.agents[id];
          if (id == a.id || std::hypot(b.info.x - a.info.x, b.info.y - a.info.y) > 12.0) continue;
          sum += b.reward;
          ++count;
        }
        const double want = (active && a.done) || count == 0 ? 0.0 : sum / count;
        ASSERT_NEAR(got.at(k), want, 1e-5) << "trial " << trial << " agent " << a.id;
        ++k;
      }
      EXPECT_EQ(k, got.size());
    }
  }
}

}  // namespace
}  // namespace copo::learner
