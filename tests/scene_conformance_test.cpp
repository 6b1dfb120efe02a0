// One conformance suite that every scene passes (later scenes join by name).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <tuple>

#include "common/random.h"
#include "sim/route_follower.h"
#include "sim/scene.h"
#include "test_util.h"

namespace copo::sim {
namespace {

// Every scene, under both respawn rules; the Tollgate also under MetaDrive's rules (the variant
// "tollgate+metadrive_rules").
class SceneConformance : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {
 protected:
  std::string scene_name() const {
    const std::string& v = std::get<0>(GetParam());
    return v.substr(0, v.find('+'));
  }
  SceneConfig config(int agents = -1) const {
    SceneConfig c;
    c.scene = scene_name();
    c.tollgate_metadrive_rules =
        std::get<0>(GetParam()).find("+metadrive_rules") != std::string::npos;
    c.respawn_rule = std::get<1>(GetParam());
    c.num_agents = agents;
    return c;
  }
  static void random_actions(const StepResult& r, Rng& rng, std::vector<AgentAction>& out) {
    out.clear();
    for (const auto& a : r.agents)
      if (!a.done)
        out.push_back(
            {a.id,
             {static_cast<float>(rng.uniform(-1, 1)), static_cast<float>(rng.uniform(-0.2, 1))}});
  }
};

TEST_P(SceneConformance, ResetSpawnsExactlyNumAgents) {
  const int capacity = scene_spec(scene_name()).network->spawn_capacity();
  for (int n : {1, 10, capacity}) {
    Scene scene(config(n));
    const StepResult& r = scene.reset(3);
    EXPECT_EQ(static_cast<int>(r.agents.size()), n);
    EXPECT_EQ(scene.num_alive(), n);
    std::set<AgentId> ids;
    for (const auto& a : r.agents) {
      ids.insert(a.id);
      EXPECT_TRUE(a.spawned);
      EXPECT_FALSE(a.done);
      EXPECT_EQ(a.reward, 0.0f);
      EXPECT_LT(a.info.speed_kmh, 1e-9);
    }
    EXPECT_EQ(static_cast<int>(ids.size()), n);
  }
  Scene scene(config());
  EXPECT_EQ(static_cast<int>(scene.reset(0).agents.size()), scene.config().num_agents);
}

// Observation size and bounds, and no NaN/Inf anywhere, over 1000 random-action steps.
TEST_P(SceneConformance, ObservationsBoundedAndFinite) {
  Scene scene(config());
  // The registered size is the documented one at 72 lidar rays (registration checks the layout
  // against it); the scene must produce rows of exactly that size.
  const int dim = scene_spec(scene_name()).observation_size + scene.config().lidar_rays - 72;
  EXPECT_EQ(scene.obs_dim(), dim);
  Rng rng(5);
  std::vector<AgentAction> actions;
  const StepResult* r = &scene.reset(5);
  int checked = 0;
  for (int t = 0; t < 1000; ++t) {
    if (r->episode_done) r = &scene.reset(100 + t);
    random_actions(*r, rng, actions);
    r = &scene.step(actions);
    ASSERT_EQ(r->obs_dim, dim);
    for (const auto& a : r->agents) {
      ASSERT_TRUE(std::isfinite(a.reward));
      ASSERT_TRUE(std::isfinite(a.info.x) && std::isfinite(a.info.y) &&
                  std::isfinite(a.info.heading));
      ASSERT_GE(a.info.route_progress, 0.0);
      ASSERT_LE(a.info.route_progress, 1.0);
      for (int k = 0; k < r->obs_dim; ++k) {
        ASSERT_TRUE(std::isfinite(a.obs[k])) << "agent " << a.id << " obs[" << k << "]";
        ASSERT_GE(a.obs[k], 0.0f) << "obs[" << k << "]";
        ASSERT_LE(a.obs[k], 1.0f) << "obs[" << k << "]";
      }
      // Terminal rewards replace the dense part (MetaDrive's Tollgate omits the -10 for a booth
      // and for leaving the block early: then the step's dense reward, a few metres of progress).
      if (a.info.termination == Termination::kSuccess) {
        ASSERT_EQ(a.reward, 10.0f);
      }
      if (a.info.termination == Termination::kCrash ||
          a.info.termination == Termination::kOutOfRoad) {
        if (config().tollgate_metadrive_rules && a.reward != -10.0f)
          ASSERT_LE(std::abs(a.reward), 3.0f);
        else
          ASSERT_EQ(a.reward, -10.0f);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 5000);
}

TEST_P(SceneConformance, RespawnsWithFreshIds) {
  Scene scene(config());
  Rng rng(9);
  std::vector<AgentAction> actions;
  const StepResult* r = &scene.reset(9);
  std::set<AgentId> seen;
  for (const auto& a : r->agents) seen.insert(a.id);
  std::set<AgentId> ended;
  int respawned = 0;
  for (int t = 0; t < 300 && !r->episode_done; ++t) {
    random_actions(*r, rng, actions);
    r = &scene.step(actions);
    std::vector<VehicleView> in_world;
    scene.vehicles(in_world);
    ASSERT_LE(static_cast<int>(in_world.size()), scene.config().num_agents);
    for (const auto& a : r->agents) {
      if (a.spawned) {
        EXPECT_TRUE(seen.insert(a.id).second) << "id " << a.id << " reused";
        EXPECT_EQ(a.reward, 0.0f);
        ++respawned;
        // Respawns happen at the upstream end of a spawn lane (slot 0: s = 4 +- 1 m from where
        // the road's slots begin).
        const AgentState* st = scene.agent(a.id);
        ASSERT_NE(st, nullptr);
        EXPECT_TRUE(scene.network().road(st->road).spawn);
        EXPECT_NEAR(st->coord.s, scene.network().road(st->road).spawn_from + 4.0, 1.0 + 1e-9);
      } else {
        EXPECT_TRUE(seen.count(a.id));
        EXPECT_FALSE(ended.count(a.id)) << "agent " << a.id << " reported after it ended";
      }
      if (a.done) ended.insert(a.id);
    }
  }
  EXPECT_GT(respawned, 10);
  // Respawning never takes the world past num_agents vehicles (alive plus obstacles).
  std::vector<VehicleView> vs;
  scene.vehicles(vs);
  EXPECT_LE(static_cast<int>(vs.size()), scene.config().num_agents);
  EXPECT_GT(static_cast<int>(ended.size()), 10);
}

TEST_P(SceneConformance, DeterministicForSeedAndActions) {
  auto run = [&](std::vector<float>& obs, std::vector<float>& rewards) {
    Scene scene(config());
    Rng rng(77);
    std::vector<AgentAction> actions;
    const StepResult* r = &scene.reset(1234);
    for (int t = 0; t < 500; ++t) {
      if (r->episode_done) r = &scene.reset(99);
      random_actions(*r, rng, actions);
      r = &scene.step(actions);
      for (const auto& a : r->agents) {
        obs.insert(obs.end(), a.obs, a.obs + r->obs_dim);
        rewards.push_back(a.reward);
        rewards.push_back(static_cast<float>(a.id));
      }
    }
  };
  std::vector<float> o1, r1, o2, r2;
  run(o1, r1);
  run(o2, r2);
  ASSERT_EQ(o1.size(), o2.size());
  ASSERT_EQ(r1.size(), r2.size());
  EXPECT_EQ(0, std::memcmp(o1.data(), o2.data(), o1.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(r1.data(), r2.data(), r1.size() * sizeof(float)));
  // A second reset with the same seed on the same object reproduces the first episode's start.
  Scene scene(config());
  const int dim = scene.obs_dim();
  const std::vector<float> first(scene.reset(5).agents[0].obs, scene.reset(5).agents[0].obs + dim);
  std::vector<AgentAction> none;
  for (int t = 0; t < 20; ++t) scene.step(none);
  const StepResult& again = scene.reset(5);
  EXPECT_EQ(0, std::memcmp(first.data(), again.agents[0].obs, dim * sizeof(float)));
}

// A crashed or out-of-road vehicle stays put for delay_done steps, other agents' lidar sees
// it, and then it is removed.
TEST_P(SceneConformance, DeadVehiclesStayForDelayDone) {
  SceneConfig c = config();
  c.delay_done = 7;
  c.respawn = false;
  Scene scene(c);
  const RoadNetwork& net = scene.network();
  const int road = net.spawn_roads()[0];
  const Road& r = net.road(road);
  const double length = r.lanes[0].length();
  // Agent 0 steers hard left into the centre line (or, where the yellow line does not end an
  // agent, MetaDrive's Bottleneck, right to the road's edge); agent 1 waits behind (in lane 1 if
  // any).
  const bool left = scene.spec().metadrive_out_of_road.yellow_line;
  const int lanes = static_cast<int>(r.lanes.size());
  const int lane0 = left ? 0 : lanes - 1;
  const int lane1 = lanes == 1 ? lane0 : left ? 1 : lanes - 2;
  ManualSpawn spawns[2] = {{road, lane0, 0.6 * length, 0.0, 0.0, 8.0, -1},
                           {road, lane1, 0.6 * length - 9.0, 0.0, 0.0, 0.0, -1}};
  scene.reset(1, spawns);
  const float steer = left ? 1.0f : -1.0f;
  std::vector<AgentAction> actions = {{0, {steer, 0.5f}}, {1, {0.0f, 0.0f}}};
  int died_at = -1;
  VehicleView dead{};
  for (int t = 0; t < 60 && died_at < 0; ++t) {
    const StepResult& r = scene.step(actions);
    for (const auto& a : r.agents)
      if (a.id == 0 && a.done) died_at = r.episode_step;
  }
  ASSERT_GT(died_at, 0) << "agent 0 never left the road";
  std::vector<VehicleView> vs;
  scene.vehicles(vs);
  for (const auto& v : vs)
    if (v.id == 0) dead = v;
  ASSERT_TRUE(dead.obstacle);
  for (int k = 1; k <= c.delay_done; ++k) {
    scene.vehicles(vs);
    bool present = false;
    for (const auto& v : vs) {
      if (v.id != 0) continue;
      present = true;
      EXPECT_EQ(v.x, dead.x);
      EXPECT_EQ(v.y, dead.y);
      EXPECT_EQ(v.heading, dead.heading);
    }
    EXPECT_TRUE(present) << "obstacle gone after " << k - 1 << " steps";
    // Agent 1's lidar equals the brute-force reference over the bodies, obstacle included,
    // and at least one ray hits the obstacle.
    const StepResult& last = scene.last();
    const AgentStep* obs1 = nullptr;
    for (const auto& a : last.agents)
      if (a.id == 1) obs1 = &a;
    ASSERT_NE(obs1, nullptr);
    const double range = scene.config().lidar_range;
    std::vector<VehicleView> bodies = vs;  // booths are bodies too
    for (const StaticBox& b : scene.spec().static_boxes)
      bodies.push_back(
          {-100, b.x, b.y, b.heading, b.length, b.width, 0.0, true, Termination::kNone});
    const auto ref = test::brute_force_lidar({obs1->info.x, obs1->info.y}, obs1->info.heading, 72,
                                             range, bodies, 1);
    for (int i = 0; i < 72; ++i) ASSERT_NEAR(obs1->obs[scene.lidar_offset() + i], ref[i], 1e-5);
    std::vector<VehicleView> only_dead = {dead};
    const auto ref_dead = test::brute_force_lidar({obs1->info.x, obs1->info.y}, obs1->info.heading,
                                                  72, range, only_dead, 1);
    EXPECT_LT(*std::min_element(ref_dead.begin(), ref_dead.end()), 1.0);
    scene.step(actions);
  }
  scene.vehicles(vs);
  for (const auto& v : vs) EXPECT_NE(v.id, 0) << "obstacle still present after delay_done steps";
}

// The episode ends once step >= horizon and every agent is done; no spawns after the horizon.
TEST_P(SceneConformance, EpisodeEndsAsSpecified) {
  SceneConfig c = config(std::min(20, scene_spec(scene_name()).network->spawn_capacity()));
  c.horizon = 60;
  Scene scene(c);
  Rng rng(3);
  std::vector<AgentAction> actions;
  const StepResult* r = &scene.reset(3);
  int steps = 0;
  while (!r->episode_done) {
    random_actions(*r, rng, actions);
    r = &scene.step(actions);
    ++steps;
    ASSERT_LT(steps, 5 * c.horizon + 1);
    if (r->episode_step >= c.horizon) {
      for (const auto& a : r->agents) EXPECT_FALSE(a.spawned) << "spawn after the horizon";
    }
    if (!r->episode_done) {
      EXPECT_TRUE(r->episode_step < c.horizon || scene.num_alive() > 0);
    }
  }
  EXPECT_GE(r->episode_step, c.horizon);
  EXPECT_EQ(scene.num_alive(), 0);
  EXPECT_THROW(scene.step(actions), std::logic_error);

  // Agents that stand still end by max_step at their own age limit; the episode then ends.
  c.max_agent_steps = 30;
  c.horizon = 20;
  c.respawn = false;
  Scene still(c);
  r = &still.reset(4);
  std::vector<AgentAction> brake;
  // Zero throttle holds a standing car (negative throttle reverses in the Parking Lot).
  for (const auto& a : r->agents) brake.push_back({a.id, {0.0f, 0.0f}});
  int max_step_ends = 0;
  while (!r->episode_done) {
    r = &still.step(brake);
    for (const auto& a : r->agents) {
      if (a.info.termination == Termination::kMaxStep) {
        EXPECT_EQ(a.info.age, 30);
        ++max_step_ends;
      }
    }
  }
  EXPECT_EQ(max_step_ends, c.num_agents);
  EXPECT_EQ(r->episode_step, 30);

  // Without respawning, the episode ends as soon as no vehicle is left.
  c = config(6);
  c.respawn = false;
  c.horizon = 1000;
  Scene empty(c);
  r = &empty.reset(8);
  int t = 0;
  while (!r->episode_done && t < 500) {
    random_actions(*r, rng, actions);
    for (auto& a : actions) a.action.throttle = 1.0f;
    r = &empty.step(actions);
    ++t;
  }
  EXPECT_TRUE(r->episode_done);
  EXPECT_LT(r->episode_step, c.horizon);
  std::vector<VehicleView> vs;
  empty.vehicles(vs);
  EXPECT_TRUE(vs.empty());
}

TEST_P(SceneConformance, NeighbourQueryMatchesBruteForce) {
  Scene scene(config());
  RouteFollower follower;
  std::vector<AgentAction> actions;
  scene.reset(21);
  std::vector<AgentId> out, alive;
  for (int t = 0; t < 50; ++t) {
    follower.act_all(scene, actions);
    const StepResult& r = scene.step(actions);
    for (const auto& a : r.agents) {
      scene.agents_within(a.id, 10.0, out);
      std::set<AgentId> expected;
      for (const auto& b : r.agents)
        if (b.id != a.id && std::hypot(b.info.x - a.info.x, b.info.y - a.info.y) <= 10.0)
          expected.insert(b.id);
      EXPECT_EQ(std::set<AgentId>(out.begin(), out.end()), expected);
    }
    scene.alive_agents(alive);
    std::set<AgentId> expect_alive;
    for (const auto& a : r.agents)
      if (!a.done) expect_alive.insert(a.id);
    EXPECT_EQ(std::set<AgentId>(alive.begin(), alive.end()), expect_alive);
  }
}

std::vector<std::string> scene_variants() {
  std::vector<std::string> v;
  for (const std::string& name : scene_names()) {
    v.push_back(name);
    if (scene_spec(name).metadrive_rules_variant) v.push_back(name + "+metadrive_rules");
  }
  return v;
}

INSTANTIATE_TEST_SUITE_P(AllScenes, SceneConformance,
                         ::testing::Combine(::testing::ValuesIn(scene_variants()),
                                            ::testing::Values("fill_in_order", "one_random")),
                         [](const auto& info) {
                           std::string name = std::get<0>(info.param);
                           std::replace(name.begin(), name.end(), '+', '_');
                           return name + "_" + std::get<1>(info.param);
                         });

}  // namespace
}  // namespace copo::sim
