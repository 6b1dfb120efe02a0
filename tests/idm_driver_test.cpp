// The rule-based driver alone on the road reaches every destination of every scene.
#include "sim/idm_driver.h"

#include <gtest/gtest.h>

#include "common/config/config_error.h"
#include "sim/scene.h"
#include "sim/scenes/tollgate.h"
#include "test_util.h"

namespace copo::sim {
namespace {

class IdmAlone : public ::testing::TestWithParam<std::string> {};

TEST_P(IdmAlone, ReachesEveryDestinationFromEverySpawnLane) {
  SceneConfig c;
  c.scene = GetParam();
  c.respawn = false;
  Scene scene(c);
  const RoadNetwork& net = scene.network();
  int runs = 0;
  for (int spawn_road : net.spawn_roads()) {
    const Road& sr = net.road(spawn_road);
    for (int lane = 0; lane < static_cast<int>(sr.lanes.size()); ++lane) {
      for (int dest : net.reachable_destinations(spawn_road)) {
        // Entrance agents of the Parking Lot park; space agents leave (the scene's own rule).
        if (net.num_zone_entries() > 0 && (sr.zone >= 0) == net.road(dest).zone_entry) continue;
        // A car cannot follow the intersection's inner U-turn lane (radius 1.75 m).
        if (GetParam() == "intersection" && lane == 0 && net.road(dest).arm == sr.arm) continue;
        ManualSpawn spawn{spawn_road, lane, 4.0, 0.0, 0.0, 0.0, dest};
        scene.reset(7, {&spawn, 1});
        IdmDriver idm;
        std::vector<AgentAction> acts;
        const AgentStep* end = nullptr;
        for (int t = 0; t < 1000 && !end; ++t) {
          idm.act_all(scene, acts);
          for (const auto& a : scene.step(acts).agents)
            if (a.done) end = &a;
        }
        ASSERT_NE(end, nullptr);
        EXPECT_EQ(end->info.termination, Termination::kSuccess)
            << sr.name << " lane " << lane << " -> " << net.road(dest).name << ": "
            << termination_name(end->info.termination) << " at (" << end->info.x << ", "
            << end->info.y << ")";
        ++runs;
      }
    }
  }
  EXPECT_GT(runs, 3);
}

INSTANTIATE_TEST_SUITE_P(AllScenes, IdmAlone, ::testing::ValuesIn(scene_names()));

// Behind a stopped car in its lane the driver stops instead of crashing.
TEST(IdmDriver, StopsBehindAnObstacle) {
  SceneConfig c;
  c.scene = "roundabout";
  c.respawn = false;
  Scene scene(c);
  const int road = test::find_road(scene.network(), "west_in");
  // Two cars stand side by side across both lanes, so there is no overtaking.
  ManualSpawn spawns[3] = {{road, 0, 4.0, 0.0, 0.0, 0.0, -1},
                           {road, 0, 50.0, 0.0, 0.0, 0.0, -1},
                           {road, 1, 50.0, 0.0, 0.0, 0.0, -1}};
  scene.reset(1, spawns);
  IdmDriver idm;
  std::vector<AgentAction> acts;
  for (int t = 0; t < 300; ++t) {
    idm.act_all(scene, acts);
    for (auto& a : acts)
      if (a.id != 0) a.action = {0.0f, -1.0f};  // the leaders stand still
    const StepResult& r = scene.step(acts);
    for (const auto& a : r.agents)
      ASSERT_FALSE(a.done) << "agent " << a.id << " ended at step " << t;
  }
  const AgentState* follower = scene.agent(0);
  ASSERT_NE(follower, nullptr);
  EXPECT_LT(follower->speed_kmh, 1.0);
  EXPECT_GT(follower->x, 30.0);
  EXPECT_LT(follower->x, 50.0 - 4.51);
}

// In the Tollgate the driver changes to an open gate, waits there, and passes.
TEST(IdmDriver, TakesAnOpenGateAndWaits) {
  SceneConfig c;
  c.scene = "tollgate";
  c.respawn = false;
  Scene scene(c);
  const int entry = test::find_road(scene.network(), "east_entry");
  for (int lane : {0, 1, 2}) {
    ManualSpawn spawn{entry, lane, 30.0, 0.0, 0.0, 0.0, -1};
    scene.reset(2, {&spawn, 1});
    IdmDriver idm;
    std::vector<AgentAction> acts;
    const AgentStep* end = nullptr;
    int max_toll_steps = 0;
    for (int t = 0; t < 1000 && !end; ++t) {
      idm.act_all(scene, acts);
      for (const auto& a : scene.step(acts).agents) {
        if (a.done) end = &a;
      }
      max_toll_steps = std::max(max_toll_steps,
                                dynamic_cast<const TollgateRules&>(scene.rules()).steps_inside(0));
    }
    ASSERT_NE(end, nullptr);
    EXPECT_EQ(end->info.termination, Termination::kSuccess)
        << "from lane " << lane << ": " << termination_name(end->info.termination);
    EXPECT_GE(max_toll_steps, 30);
  }
}

}  // namespace
}  // namespace copo::sim

namespace copo::sim {
namespace {

// Mixed populations: about the configured fraction of new vehicles is rule-based; they never
// appear in step results (no training data), other agents' lidar sees them, and their
// terminations are tallied separately.
TEST(MixedPopulation, RuleBasedVehiclesAreSeenButNotAgents) {
  SceneConfig c;
  c.scene = "roundabout";
  c.idm_fraction = 0.5;
  Scene scene(c);
  IdmDriver learners_policy;
  std::vector<AgentAction> acts;
  std::vector<VehicleView> vs;
  int rule_based_seen_by_lidar = 0, checked = 0;
  const StepResult* r = &scene.reset(3);
  for (int t = 0; t < 1000 && !r->episode_done; ++t) {
    learners_policy.act_all(scene, acts);
    r = &scene.step(acts);
    scene.vehicles(vs);
    for (const auto& a : r->agents) {
      const AgentState* st = scene.agent(a.id);
      if (st) {
        ASSERT_FALSE(st->rule_based) << "rule-based vehicle " << a.id << " in the results";
      }
    }
    if (t % 50 == 0 && !r->agents.empty()) {
      const AgentStep& a = r->agents[0];
      const auto ref =
          test::brute_force_lidar({a.info.x, a.info.y}, a.info.heading, 72, 40.0, vs, a.id);
      for (int i = 0; i < 72; ++i) ASSERT_NEAR(a.obs[scene.lidar_offset() + i], ref[i], 1e-5);
      std::vector<VehicleView> only_rule_based;
      for (const auto& v : vs)
        if (v.rule_based) only_rule_based.push_back(v);
      const auto ref_rb = test::brute_force_lidar({a.info.x, a.info.y}, a.info.heading, 72, 40.0,
                                                  only_rule_based, a.id);
      rule_based_seen_by_lidar += *std::min_element(ref_rb.begin(), ref_rb.end()) < 1.0f;
      ++checked;
    }
  }
  const PopulationCounts& rb = scene.counts(true);
  const PopulationCounts& learners = scene.counts(false);
  const double fraction = static_cast<double>(rb.spawned) / (rb.spawned + learners.spawned);
  EXPECT_NEAR(fraction, 0.5, 0.15);
  EXPECT_GE(rb.ended.total(), 5);
  EXPECT_GT(rule_based_seen_by_lidar, checked / 2);
}

TEST(MixedPopulation, FractionBoundsAndExtremes) {
  SceneConfig c;
  c.scene = "intersection";
  c.idm_fraction = 1.5;
  EXPECT_THROW(Scene{c}, ConfigError);
  c.idm_fraction = 1.0;
  Scene all_rule_based(c);
  const StepResult* r = &all_rule_based.reset(1);
  EXPECT_TRUE(r->agents.empty());
  std::vector<AgentAction> none;
  for (int t = 0; t < 300; ++t) r = &all_rule_based.step(none);
  EXPECT_TRUE(r->agents.empty());
  EXPECT_GT(all_rule_based.counts(true).ended.count(Termination::kSuccess), 0);
  EXPECT_EQ(all_rule_based.counts(false).spawned, 0);
}

}  // namespace
}  // namespace copo::sim
