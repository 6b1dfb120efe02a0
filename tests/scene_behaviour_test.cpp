// Targeted behaviour of the scenes: crashes, leaving the road, reaching destinations, steering.
#include <gtest/gtest.h>

#include "common/config/config_error.h"
#include "sim/route_follower.h"
#include "sim/scene.h"
#include "test_util.h"

namespace copo::sim {
namespace {

using test::find_step;
using test::lone_config;

TEST(SceneBehaviour, HeadOnPairCrashes) {
  Scene scene(lone_config("roundabout"));
  const int road = test::find_road(scene.network(), "west_in");
  ManualSpawn spawns[2] = {{road, 0, 15.0, 0.0, 0.0, 0.0, -1}, {road, 0, 35.0, 0.0, kPi, 0.0, -1}};
  scene.reset(1, spawns);
  std::vector<AgentAction> full = {{0, {0.0f, 1.0f}}, {1, {0.0f, 1.0f}}};
  Termination t0 = Termination::kNone, t1 = Termination::kNone;
  float r0 = 0, r1 = 0;
  for (int t = 0; t < 100 && (t0 == Termination::kNone || t1 == Termination::kNone); ++t) {
    const StepResult& r = scene.step(full);
    if (const AgentStep* a = find_step(r, 0); a && a->done)
      t0 = a->info.termination, r0 = a->reward;
    if (const AgentStep* a = find_step(r, 1); a && a->done)
      t1 = a->info.termination, r1 = a->reward;
  }
  EXPECT_EQ(t0, Termination::kCrash);
  EXPECT_EQ(t1, Termination::kCrash);
  EXPECT_EQ(r0, -10.0f);
  EXPECT_EQ(r1, -10.0f);
}

class LeaveRoad : public ::testing::TestWithParam<std::tuple<std::string, float>> {};

// Full steering either way leaves the road (the yellow centre line on the left, the white
// edge on the right) with the out-of-road penalty.
TEST_P(LeaveRoad, HardSteeringIsOutOfRoad) {
  const auto [scene_name, steer] = GetParam();
  Scene scene(lone_config(scene_name));
  const int road = test::find_road(scene.network(), "west_in");
  ManualSpawn spawn{road, 0, 20.0, 0.0, 0.0, 5.0, -1};
  scene.reset(2, {&spawn, 1});
  std::vector<AgentAction> act = {{0, {steer, 0.5f}}};
  const AgentStep* end = nullptr;
  for (int t = 0; t < 100 && !end; ++t) {
    const StepResult& r = scene.step(act);
    if (const AgentStep* a = find_step(r, 0); a && a->done) end = a;
  }
  ASSERT_NE(end, nullptr);
  EXPECT_EQ(end->info.termination, Termination::kOutOfRoad);
  EXPECT_EQ(end->reward, -10.0f);
  // It left sideways, not by driving off the end of the arm.
  EXPECT_LT(end->info.x, 40.0);
  // Over the yellow centre line to the left; over the white edge line to the right (before
  // leaving every lane).
  EXPECT_EQ(end->info.out_cause,
            steer > 0 ? OutOfRoadCause::kYellowLine : OutOfRoadCause::kWhiteLine);
}

INSTANTIATE_TEST_SUITE_P(BothWays, LeaveRoad,
                         ::testing::Combine(::testing::Values("roundabout", "intersection"),
                                            ::testing::Values(1.0f, -1.0f)));

TEST(SceneBehaviour, PositiveSteeringTurnsLeft) {
  Scene scene(lone_config("roundabout"));
  ManualSpawn spawn{test::find_road(scene.network(), "west_in"), 1, 10.0, 0.0, 0.0, 8.0, -1};
  scene.reset(3, {&spawn, 1});
  std::vector<AgentAction> act = {{0, {0.3f, 0.2f}}};
  // The first 4 steps it falls onto its wheels (spawn_at_rest off), then it turns.
  for (int t = 0; t < 10; ++t) scene.step(act);
  EXPECT_GT(scene.last().agents[0].info.heading, 0.05);
  // Steering observation reflects the applied angle: 0.3 * 40 degrees -> (0.3 + 1) / 2.
  EXPECT_NEAR(scene.last().agents[0].obs[4], 0.65, 1e-3);
}

// MetaDrive 0.2.5's steering observation (for policies trained there): the [-1, 1] steering
// divided by 60; nothing else in the observation changes.
TEST(SceneBehaviour, MetadriveSteeringObservationIsTheOriginalQuirk) {
  std::vector<std::vector<float>> obs;
  for (bool quirk : {false, true}) {
    SceneConfig c = lone_config("roundabout");
    c.metadrive_steering_obs = quirk;
    Scene scene(c);
    ManualSpawn spawn{test::find_road(scene.network(), "west_in"), 1, 10.0, 0.0, 0.0, 8.0, -1};
    scene.reset(3, {&spawn, 1});
    std::vector<AgentAction> act = {{0, {0.3f, 0.2f}}};
    for (int t = 0; t < 5; ++t) scene.step(act);
    const auto& a = scene.last().agents[0];
    obs.emplace_back(a.obs, a.obs + scene.obs_dim());
  }
  EXPECT_NEAR(obs[0][4], 0.65, 1e-3);
  EXPECT_NEAR(obs[1][4], (0.3 / 60.0 + 1.0) / 2.0, 1e-5);
  obs[1][4] = obs[0][4];
  EXPECT_EQ(obs[0], obs[1]);
}

// MetaDrive 0.2.5's whole ego state: the steering quirk, the action before the last one in the
// "previous action" entries, and the lateral position positive to the right; nothing else changes.
TEST(SceneBehaviour, MetadriveEgoObservationFollowsItsConventions) {
  std::vector<std::vector<float>> obs;
  for (bool quirk : {false, true}) {
    SceneConfig c = lone_config("roundabout");
    c.metadrive_ego_obs = quirk;
    Scene scene(c);
    // Spawned 0.6 m left of the lane centre, so the lateral entry is well away from 0.5.
    ManualSpawn spawn{test::find_road(scene.network(), "west_in"), 1, 10.0, 0.6, 0.0, 8.0, -1};
    scene.reset(3, {&spawn, 1});
    const Action actions[3] = {{0.1f, 0.5f}, {-0.2f, 0.4f}, {0.3f, 0.2f}};
    for (const Action& act : actions) {
      std::vector<AgentAction> step = {{0, act}};
      scene.step(step);
    }
    const auto& a = scene.last().agents[0];
    obs.emplace_back(a.obs, a.obs + scene.obs_dim());
  }
  const std::vector<float>& ours = obs[0];
  const std::vector<float>& md = obs[1];
  EXPECT_NEAR(ours[4], (0.3 + 1.0) / 2.0, 1e-3);
  EXPECT_NEAR(md[4], (0.3 / 60.0 + 1.0) / 2.0, 1e-5);
  EXPECT_FLOAT_EQ(ours[5], (0.3f + 1.0f) / 2.0f);  // the last action
  EXPECT_FLOAT_EQ(ours[6], (0.2f + 1.0f) / 2.0f);
  EXPECT_FLOAT_EQ(md[5], (-0.2f + 1.0f) / 2.0f);  // the one before it
  EXPECT_FLOAT_EQ(md[6], (0.4f + 1.0f) / 2.0f);
  EXPECT_GT(ours[8], 0.55f);  // left of the centre: above 0.5 in ours, below in MetaDrive's
  EXPECT_NEAR(md[8], 1.0f - ours[8], 1e-6);
  std::vector<float> rest_ours = ours, rest_md = md;
  for (int i : {4, 5, 6, 8}) rest_ours[i] = rest_md[i] = 0.0f;
  EXPECT_EQ(rest_ours, rest_md);
}

class ReachDestination : public ::testing::TestWithParam<std::string> {};

// A vehicle driven along its route by the lane follower reaches each destination and gets +10;
// its dense rewards along the way are positive (progress + speed).
TEST_P(ReachDestination, FollowerSucceedsToEveryArm) {
  Scene scene(lone_config(GetParam()));
  const RoadNetwork& net = scene.network();
  RouteFollower follower(30.0);
  const int west_in = test::find_road(net, "west_in");
  for (int lane : {0, 1})
    for (int dest : net.destination_roads()) {
      // The intersection's inner U-turn lane has a 1.75 m radius, tighter than a car can turn
      // (wheelbase 2.47 m, 40 degrees of steering): a U-turn is made from the outer lane.
      if (GetParam() == "intersection" && lane == 0 && net.road(dest).arm == net.road(west_in).arm)
        continue;
      ManualSpawn spawn{west_in, lane, 8.0, 0.0, 0.0, 0.0, dest};
      scene.reset(4, {&spawn, 1});
      std::vector<AgentAction> act;
      const AgentStep* end = nullptr;
      double dense_sum = 0.0;
      int t = 0;
      for (; t < 1000 && !end; ++t) {
        follower.act_all(scene, act);
        const StepResult& r = scene.step(act);
        const AgentStep* a = find_step(r, 0);
        ASSERT_NE(a, nullptr);
        if (a->done)
          end = a;
        else
          dense_sum += a->reward;
      }
      ASSERT_NE(end, nullptr) << "no end for destination " << net.road(dest).name;
      EXPECT_EQ(end->info.termination, Termination::kSuccess)
          << net.road(dest).name << " from lane " << lane << " ended as "
          << termination_name(end->info.termination);
      EXPECT_EQ(end->reward, 10.0f);
      EXPECT_DOUBLE_EQ(end->info.route_progress, 1.0);
      EXPECT_GT(dense_sum, 0.5 * (t - 40));  // ~0.87 per step at 30 km/h, less while accelerating
    }
}

INSTANTIATE_TEST_SUITE_P(BothScenes, ReachDestination,
                         ::testing::Values("roundabout", "intersection"));

TEST(SceneBehaviour, LidarOfHandPlacedVehiclesMatchesBruteForce) {
  SceneConfig c = lone_config("intersection");
  c.spawn_at_rest = true;  // on their wheels at once, so that the lidar's plane cuts every one
  Scene scene(c);
  const RoadNetwork& net = scene.network();
  std::vector<ManualSpawn> spawns;
  const char* roads[] = {"west_in", "south_in", "east_in", "north_in", "west_out"};
  for (int k = 0; k < 5; ++k)
    for (double s : {20.0, 45.0, 56.0})
      spawns.push_back({test::find_road(net, roads[k]), k % 2, s, 0.3, 0.1 * k, 0.0,
                        k == 4 ? test::find_road(net, roads[k]) : -1});
  const StepResult& r = scene.reset(6, spawns);
  std::vector<VehicleView> vs;
  scene.vehicles(vs);
  ASSERT_EQ(vs.size(), spawns.size());
  for (const auto& a : r.agents) {
    const auto ref =
        test::brute_force_lidar({a.info.x, a.info.y}, a.info.heading, 72, 40.0, vs, a.id);
    int hits = 0;
    for (int i = 0; i < 72; ++i) {
      ASSERT_NEAR(a.obs[19 + i], ref[i], 1e-5) << "agent " << a.id << " ray " << i;
      hits += ref[i] < 1.0;
    }
    EXPECT_GT(hits, 0);
  }
}

// MetaDrive 0.2.5 places a vehicle with its chassis floor at HEIGHT / 2 + 1 m and lets it fall:
// its wheels touch the ground after about 0.45 s, so full throttle moves it only from step 5.
TEST(SceneBehaviour, PlacedVehiclesFallOntoTheirWheels) {
  for (bool at_rest : {false, true}) {
    SceneConfig c = lone_config("intersection");
    c.spawn_at_rest = at_rest;
    Scene scene(c);
    ManualSpawn spawn{test::find_road(scene.network(), "west_in"), 0, 20.0, 0.0, 0.0, 0.0, -1};
    scene.reset(1, {&spawn, 1});
    EXPECT_NEAR(scene.agent(0)->z, at_rest ? 0.539 : 0.5 * 1.19 + 1.0, 1e-3);
    std::vector<AgentAction> go = {{0, {0.0f, 1.0f}}};
    for (int t = 1; t <= 4; ++t) {
      scene.step(go);
      if (!at_rest) EXPECT_EQ(scene.agent(0)->speed_kmh, 0.0) << "step " << t;
    }
    if (at_rest) EXPECT_GT(scene.agent(0)->speed_kmh, 3.0);
    for (int t = 5; t <= 30; ++t) scene.step(go);
    EXPECT_NEAR(scene.agent(0)->z, 0.539, 0.01);  // at rest on its suspension
    EXPECT_GT(scene.agent(0)->speed_kmh, 15.0);
  }
}

// MetaDrive's lidar is a ray test 1.2 m above the ground: the vehicles of a reset, still falling,
// are above it for their first 3 steps.
TEST(SceneBehaviour, LidarSeesOnlyTheBodiesItsPlaneCuts) {
  for (bool every_height : {false, true}) {
    SceneConfig c = lone_config("intersection");
    c.lidar_sees_every_height = every_height;
    Scene scene(c);
    const int west = test::find_road(scene.network(), "west_in");
    std::vector<ManualSpawn> spawns = {{west, 0, 20.0, 0.0, 0.0, 0.0, -1},
                                       {west, 0, 30.0, 0.0, 0.0, 0.0, -1}};
    auto hits = [&](const StepResult& r) {
      int n = 0;
      for (int i = 0; i < 72; ++i) n += r.agents[0].obs[scene.lidar_offset() + i] < 1.0f;
      return n;
    };
    const StepResult& r0 = scene.reset(1, spawns);
    if (every_height) {
      EXPECT_GT(hits(r0), 0);
    } else {
      EXPECT_EQ(hits(r0), 0);
    }
    std::vector<AgentAction> none;
    for (int t = 0; t < 3; ++t) scene.step(none);
    EXPECT_GT(hits(scene.last()), 0);  // landed: the plane cuts the other body
    std::vector<VehicleView> vs;
    scene.vehicles(vs);
    const auto& a = scene.last().agents[0];
    const auto ref = test::brute_force_lidar({a.info.x, a.info.y}, a.info.heading, 72, 40.0, vs,
                                             a.id, every_height);
    for (int i = 0; i < 72; ++i) EXPECT_NEAR(a.obs[scene.lidar_offset() + i], ref[i], 1e-5);
  }
}

// MetaDrive's multi-agent scenes spawn its DefaultVehicle, whose forces are drawn per vehicle:
// engine 750 + 100 u and brake 80 + 100 u newtons per wheel, for one uniform u.
TEST(SceneBehaviour, VehicleForcesAreDrawnPerVehicle) {
  SceneConfig c;
  c.scene = "roundabout";
  Scene scene(c);
  scene.reset(4);
  std::vector<AgentId> ids;
  scene.alive_agents(ids);
  double lo = 1e9, hi = 0;
  for (AgentId id : ids) {
    const AgentState* a = scene.agent(id);
    EXPECT_GE(a->engine_force, 750.0);
    EXPECT_LE(a->engine_force, 850.0);
    EXPECT_NEAR(a->brake_force, a->engine_force - 670.0, 1e-9);
    lo = std::min(lo, a->engine_force);
    hi = std::max(hi, a->engine_force);
  }
  EXPECT_GT(hi - lo, 50.0);  // 40 draws spread over most of the range
  c.uniform_vehicles = true;
  Scene uniform(c);
  uniform.reset(4);
  uniform.alive_agents(ids);
  for (AgentId id : ids) {
    EXPECT_EQ(uniform.agent(id)->engine_force, 800.0);
    EXPECT_EQ(uniform.agent(id)->brake_force, 150.0);
  }
}

TEST(SceneBehaviour, BadActionsAndIds) {
  Scene scene(lone_config("roundabout"));
  scene.reset(1);
  std::vector<AgentAction> bad = {{0, {std::nanf(""), INFINITY}}};
  const StepResult& r = scene.step(bad);
  for (const auto& a : r.agents)
    for (int k = 0; k < r.obs_dim; ++k) ASSERT_TRUE(std::isfinite(a.obs[k]));
  std::vector<AgentAction> unknown = {{12345, {0, 0}}};
  EXPECT_THROW(scene.step(unknown), std::invalid_argument);
}

// The respawn rules: "one_random" spawns at most one agent per env step; "fill_in_order" fills
// several free slots in one step when crashes free them together. Other names are refused.
TEST(SceneBehaviour, RespawnRulesDifferInHowManySpawnPerStep) {
  for (const std::string rule : {"fill_in_order", "one_random"}) {
    SceneConfig c;
    c.scene = "roundabout";
    c.respawn_rule = rule;
    Scene scene(c);
    scene.reset(3);
    Rng rng(1);
    std::vector<AgentAction> actions;
    int most = 0, spawned = 0;
    for (int t = 0; t < 400; ++t) {
      actions.clear();
      for (const auto& a : scene.last().agents)
        if (!a.done) actions.push_back({a.id, {static_cast<float>(rng.uniform(-1, 1)), 1.0f}});
      int now = 0;
      for (const auto& a : scene.step(actions).agents) now += a.spawned;
      most = std::max(most, now);
      spawned += now;
    }
    EXPECT_GT(spawned, 20) << rule;  // full throttle and random steering: many end and respawn
    if (rule == "one_random")
      EXPECT_EQ(most, 1);
    else
      EXPECT_GT(most, 1);
  }
  SceneConfig bad;
  bad.respawn_rule = "all_at_once";
  EXPECT_THROW(resolve_scene_config(bad), ConfigError);
  apply_scene_override(bad, "respawn_rule=one_random");
  EXPECT_EQ(resolve_scene_config(bad).respawn_rule, "one_random");
}

}  // namespace
}  // namespace copo::sim
