// Scene rules of the Tollgate and the Bottleneck.
#include <gtest/gtest.h>

#include <map>

#include "common/config/config_error.h"
#include "sim/route_follower.h"
#include "sim/scene.h"
#include "test_util.h"

namespace copo::sim {
namespace {

using test::find_step;
using test::lone_config;

// Drives agent 0 along lane `lane` of the Tollgate at `speed_kmh`; when `wait` is set it stops
// inside the toll block until the wait flag is up. Returns the agent's last step.
AgentStep drive_tollgate(int lane, double speed_kmh, bool wait, std::vector<float>* block_rewards,
                         bool metadrive_rules = false) {
  SceneConfig config = lone_config("tollgate");
  config.tollgate_metadrive_rules = metadrive_rules;
  Scene scene(config);
  const int entry = test::find_road(scene.network(), "east_entry");
  ManualSpawn spawn{entry, lane, 40.0, 0.0, 0.0, speed_kmh / 3.6, -1};
  scene.reset(1, {&spawn, 1});
  RouteFollower follower(speed_kmh);
  const int flag_inside = scene.obs_dim() - 2, flag_waited = scene.obs_dim() - 1;
  for (int t = 0; t < 2000; ++t) {
    const StepResult& last = scene.last();
    const AgentStep* me = find_step(last, 0);
    if (!me || me->done) return me ? *me : AgentStep{};
    Action act = follower.act(scene, 0);
    if (wait && me->obs[flag_inside] > 0.5f && me->obs[flag_waited] < 0.5f) act.throttle = -1.0f;
    std::vector<AgentAction> acts = {{0, act}};
    const StepResult& r = scene.step(acts);
    const AgentStep* now = find_step(r, 0);
    if (now && block_rewards && now->obs[flag_inside] > 0.5f && !now->done)
      block_rewards->push_back(now->reward);
    if (now && now->done) return *now;
  }
  return {};
}

TEST(Tollgate, NotWaitingInTheGateIsOutOfRoad) {
  std::vector<float> rewards;
  const AgentStep end = drive_tollgate(0, 20.0, false, &rewards);
  EXPECT_EQ(end.info.termination, Termination::kOutOfRoad);
  EXPECT_EQ(end.reward, -10.0f);
  EXPECT_GT(end.info.x, 117.0);  // it ended on leaving the block
  EXPECT_LT(end.info.x, 125.0);
  // Inside the block above 3 km/h the dense reward is the overspeed penalty -0.5 v / 80.
  ASSERT_FALSE(rewards.empty());
  for (float r : rewards) EXPECT_LT(r, 0.0f);
}

TEST(Tollgate, WaitingInTheGatePasses) {
  const AgentStep end = drive_tollgate(0, 10.0, true, nullptr);
  EXPECT_EQ(end.info.termination, Termination::kSuccess) << termination_name(end.info.termination);
  EXPECT_EQ(end.reward, 10.0f);
}

TEST(Tollgate, DrivingIntoABoothIsACrash) {
  const AgentStep end = drive_tollgate(1, 15.0, false, nullptr);
  EXPECT_EQ(end.info.termination, Termination::kCrash);
  EXPECT_EQ(end.reward, -10.0f);
  EXPECT_LT(end.info.x, 112.0);
}

// tollgate_metadrive_rules: the same ends without the -10, and waiting still passes.
TEST(TollgateMetaDriveRules, LeavingEarlyEndsOutOfRoadWithoutThePenalty) {
  const AgentStep end = drive_tollgate(0, 20.0, false, nullptr, true);
  EXPECT_EQ(end.info.termination, Termination::kOutOfRoad);
  EXPECT_GT(end.reward, -1.0f);
  EXPECT_GT(end.info.x, 117.0);
}

TEST(TollgateMetaDriveRules, ABoothEndsTheAgentWithoutThePenalty) {
  const AgentStep end = drive_tollgate(1, 15.0, false, nullptr, true);
  EXPECT_EQ(end.info.termination, Termination::kCrash);
  EXPECT_GT(end.reward, -1.0f);
}

TEST(TollgateMetaDriveRules, WaitingInTheGatePasses) {
  const AgentStep end = drive_tollgate(0, 10.0, true, nullptr, true);
  EXPECT_EQ(end.info.termination, Termination::kSuccess) << termination_name(end.info.termination);
}

// Agents that wait in the block until their flag is up. The well-posed flag, once up, stays up
// while the agent is inside; under MetaDrive's rules a respawn resets the counter that every
// respawned agent reads, so some agent's flag drops back while it is still inside.
int flags_dropped_inside(bool metadrive_rules) {
  SceneConfig config;
  config.scene = "tollgate";
  config.num_agents = 12;
  config.tollgate_metadrive_rules = metadrive_rules;
  Scene scene(config);
  scene.reset(3);
  RouteFollower follower(12.0);
  const int flag_inside = scene.obs_dim() - 2, flag_waited = scene.obs_dim() - 1;
  std::map<AgentId, float> last_flag;
  int dropped = 0, respawned_inside_with_flag = 0;
  for (int t = 0; t < 1000; ++t) {
    std::vector<AgentAction> acts;
    for (const AgentStep& a : scene.last().agents) {
      if (a.done) continue;
      Action act = follower.act(scene, a.id);
      if (a.obs[flag_inside] > 0.5f && a.obs[flag_waited] < 0.5f) act.throttle = -1.0f;
      acts.push_back({a.id, act});
    }
    const StepResult& r = scene.step(acts);
    for (const AgentStep& a : r.agents) {
      if (a.done || a.obs[flag_inside] < 0.5f) {
        last_flag.erase(a.id);
        continue;
      }
      auto it = last_flag.find(a.id);
      if (it != last_flag.end() && it->second > 0.5f && a.obs[flag_waited] < 0.5f) ++dropped;
      respawned_inside_with_flag += a.obs[flag_waited] > 0.5f;
      last_flag[a.id] = a.obs[flag_waited];
    }
    if (r.episode_done) break;
  }
  EXPECT_GT(respawned_inside_with_flag, 0) << "no agent ever waited long enough";
  return dropped;
}

TEST(TollgateMetaDriveRules, ARespawnResetsTheSharedWaitFlag) {
  EXPECT_EQ(flags_dropped_inside(false), 0);
  EXPECT_GT(flags_dropped_inside(true), 0);
}

TEST(TollgateMetaDriveRules, RefusedOnOtherScenes) {
  SceneConfig c;
  c.scene = "roundabout";
  c.tollgate_metadrive_rules = true;
  EXPECT_THROW(resolve_scene_config(c), ConfigError);
}

TEST(Tollgate, BoothsAreSeenByTheLidar) {
  Scene scene(lone_config("tollgate"));
  const int block = test::find_road(scene.network(), "east_toll_block");
  // Parked in gate lane 2 at the block's entrance: booths on lanes 1 and 3 beside it.
  ManualSpawn spawn{block, 2, 1.0, 0.0, 0.0, 0.0, -1};
  const StepResult& r = scene.reset(1, {&spawn, 1});
  const float* lidar = r.agents[0].obs + scene.lidar_offset();
  // Ray 18 points right (lane 3's booth), ray 54 left (lane 1's booth): 3.5 - 1.75 = 1.75 m.
  EXPECT_NEAR(lidar[18] * 20.0, 1.75, 0.05);
  EXPECT_NEAR(lidar[54] * 20.0, 1.75, 0.05);
  EXPECT_EQ(scene.spec().static_boxes.size(), 8u);
}

TEST(Bottleneck, SteeringOutOfTheNeckIsOutOfRoad) {
  for (float steer : {1.0f, -1.0f}) {
    Scene scene(lone_config("bottleneck"));
    const int neck = test::find_road(scene.network(), "east_neck");
    ManualSpawn spawn{neck, 0, 2.0, 0.0, 0.0, 6.0, -1};
    scene.reset(1, {&spawn, 1});
    const AgentStep* end = nullptr;
    for (int t = 0; t < 50 && !end; ++t) {
      std::vector<AgentAction> acts = {{0, {steer, 0.3f}}};
      const StepResult& r = scene.step(acts);
      if (const AgentStep* a = find_step(r, 0); a && a->done) end = a;
    }
    ASSERT_NE(end, nullptr);
    EXPECT_EQ(end->info.termination, Termination::kOutOfRoad);
    EXPECT_LT(end->info.x, 100.0);  // still beside the neck
  }
}

// MetaDrive's Bottleneck ends an agent on its yellow centre line (cross_yellow_line_done); road
// network version 2, kept for the checkpoints trained on it, let it drive on.
TEST(Bottleneck, TouchingTheYellowLineIsOutOfRoad) {
  int ended[2] = {-1, -1};
  Termination how[2] = {Termination::kNone, Termination::kNone};
  for (bool allowed : {false, true}) {
    SceneConfig config = lone_config("bottleneck");
    if (allowed) config.road_network_version = 2;
    Scene scene(config);
    const int entry = test::find_road(scene.network(), "west_entry");
    const Lane& lane = scene.network().road(entry).lanes[0];
    ASSERT_EQ(config.road_network_version, allowed ? 2 : kLatestRoadNetwork);
    ASSERT_TRUE(lane.left_line == LineType::kContinuousYellow ||
                lane.right_line == LineType::kContinuousYellow);
    const float toward = lane.left_line == LineType::kContinuousYellow ? 1.0f : -1.0f;
    ManualSpawn spawn{entry, 0, 15.0, 0.0, 0.0, 5.0, -1};
    scene.reset(1, {&spawn, 1});
    for (int t = 0; t < 40 && ended[allowed] < 0; ++t) {
      // Toward the line for a second, then straight: the car crosses it at a shallow angle.
      std::vector<AgentAction> acts = {{0, {t < 10 ? 0.4f * toward : 0.0f, 0.2f}}};
      const StepResult& r = scene.step(acts);
      if (const AgentStep* a = find_step(r, 0); a && a->done) {
        ended[allowed] = r.episode_step;
        how[allowed] = a->info.termination;
      }
    }
  }
  ASSERT_GT(ended[0], 0) << "the agent never reached the yellow line";
  EXPECT_EQ(how[0], Termination::kOutOfRoad);
  EXPECT_TRUE(ended[1] < 0 || ended[1] > ended[0]);
}

// From version 3 the westward exits of the Bottleneck and the Tollgate are MetaDrive's
// destination roads: they end 10 m before the map's edge, where its lead-in road goes on.
TEST(CorridorScenes, WestwardDestinationEndsTenMetresBeforeTheEdge) {
  for (const char* name : {"bottleneck", "tollgate"}) {
    SCOPED_TRACE(name);
    for (int version : {2, 3}) {
      const auto net = scene_spec(name, version).network;
      const Road& exit = net->road(test::find_road(*net, "west_exit"));
      ASSERT_TRUE(exit.destination);
      const Vec2 end = exit.lanes[0].position(exit.lanes[0].length());
      EXPECT_NEAR(end.x, version >= 3 ? 10.0 : 0.0, 1e-9);
      bool has_tail = false;
      for (int r = 0; r < net->num_roads(); ++r) has_tail |= net->road(r).name == "west_exit_tail";
      EXPECT_EQ(has_tail, version >= 3);
    }
  }
}

TEST(Bottleneck, FollowerMergesThroughTheNeck) {
  Scene scene(lone_config("bottleneck"));
  const int entry = test::find_road(scene.network(), "west_entry");
  for (int lane : {0, 3}) {
    ManualSpawn spawn{entry, lane, 10.0, 0.0, 0.0, 0.0, -1};
    scene.reset(2, {&spawn, 1});
    RouteFollower follower(20.0);
    const AgentStep* end = nullptr;
    std::vector<AgentAction> acts;
    for (int t = 0; t < 1000 && !end; ++t) {
      follower.act_all(scene, acts);
      if (const AgentStep* a = find_step(scene.step(acts), 0); a && a->done) end = a;
    }
    ASSERT_NE(end, nullptr);
    EXPECT_EQ(end->info.termination, Termination::kSuccess)
        << "from lane " << lane << ": " << termination_name(end->info.termination);
  }
}

TEST(CorridorScenes, SideDetectorSeesTheRoadEdges) {
  Scene scene(lone_config("bottleneck"));
  const int entry = test::find_road(scene.network(), "east_entry");
  // Lane 1 of 4, centred: the yellow line is 1.5 lanes to the left, the white edge 2.5 to the
  // right. The side detector has 4 rays, starting 90 degrees right of the heading as
  // MetaDrive's do: ray 0 points right, ray 2 left (50 m range). The rays stop at the line
  // bodies' near edge, 0.0375 m before the line.
  constexpr double kBody = 0.0375;
  ManualSpawn spawn{entry, 1, 20.0, 0.0, 0.0, 0.0, -1};
  const StepResult& r = scene.reset(1, {&spawn, 1});
  const float* side = r.agents[0].obs;
  EXPECT_NEAR(side[2] * 50.0, 1.5 * kLaneWidth - kBody, 1e-3);
  EXPECT_NEAR(side[0] * 50.0, 2.5 * kLaneWidth - kBody, 1e-3);
  // Lane-line detector (after the 4 side and 6 ego values, 20 m): the broken lines beside the
  // lane are 1.75 m away on both sides where a dash is: 10 m after the road's split (the 10 m
  // lead-in road MetaDrive builds), on the dash at 9-10.5 m.
  const float* lines = side + 4 + 6;
  EXPECT_NEAR(lines[0] * 20.0, 0.5 * kLaneWidth - kBody, 1e-3);
  EXPECT_NEAR(lines[2] * 20.0, 0.5 * kLaneWidth - kBody, 1e-3);
  // Between two dashes (2.6 m after one starts) the rays pass through every broken line (their
  // dashes are in step across the road) to the white edge and the yellow line.
  ManualSpawn gap = spawn;
  gap.s = 21.6;
  Scene other(lone_config("bottleneck"));
  const float* gap_lines = other.reset(1, {&gap, 1}).agents[0].obs + 4 + 6;
  EXPECT_NEAR(gap_lines[0] * 20.0, 2.5 * kLaneWidth - kBody, 1e-3);
  EXPECT_NEAR(gap_lines[2] * 20.0, 1.5 * kLaneWidth - kBody, 1e-3);
  // Old checkpoints' detectors (detectors_start_ahead) start straight ahead: ray 1 right; and
  // with the first road network they see solid lines of no width.
  SceneConfig legacy = lone_config("bottleneck");
  legacy.detectors_start_ahead = true;
  legacy.road_network_version = 1;
  Scene old(legacy);
  const float* old_side = old.reset(1, {&gap, 1}).agents[0].obs;
  EXPECT_NEAR(old_side[1] * 50.0, 2.5 * kLaneWidth, 1e-3);
  EXPECT_NEAR(old_side[3] * 50.0, 1.5 * kLaneWidth, 1e-3);
  EXPECT_NEAR(old_side[4 + 6 + 1] * 20.0, 0.5 * kLaneWidth, 1e-3);
}

}  // namespace
}  // namespace copo::sim
