// Parking Lot rules: space assignment, parking success, reverse driving.
#include "sim/scenes/parking_lot.h"

#include <gtest/gtest.h>

#include <set>

#include "common/random.h"
#include "sim/route_follower.h"
#include "sim/scene.h"
#include "test_util.h"

namespace copo::sim {
namespace {

const ParkingLotRules& parking_rules(const Scene& scene) {
  return dynamic_cast<const ParkingLotRules&>(scene.rules());
}

SceneConfig parking(bool respawn = true) {
  SceneConfig c;
  c.scene = "parking_lot";
  c.respawn = respawn;
  return c;
}

TEST(ParkingLot, LayoutAndSpawnPoints) {
  Scene scene(parking());
  const RoadNetwork& net = scene.network();
  EXPECT_EQ(net.num_zone_entries(), 8);
  EXPECT_EQ(net.spawn_capacity(), 11);  // 3 entrances + 8 spaces
  EXPECT_EQ(scene.config().num_agents, 10);
  EXPECT_EQ(scene.obs_dim(), 91);
  // Space 1 is on the -y side at x = 24, space 5 on the +y side at the same x.
  const Lane& s1 = net.road(net.zone_entry_road(0)).lanes[0];
  const Lane& s5 = net.road(net.zone_entry_road(4)).lanes[0];
  EXPECT_NEAR(s1.start().x, 24.0, 1e-9);
  EXPECT_LT(s1.end().y, s1.start().y);
  EXPECT_NEAR(s5.start().x, 24.0, 1e-9);
  EXPECT_GT(s5.end().y, s5.start().y);
  EXPECT_NEAR(s1.length(), 8.0, 1e-9);
  // Every space can be reached from every entrance and left towards every exit.
  for (int e : net.spawn_roads()) {
    const bool is_space = net.road(e).zone >= 0;
    int spaces = 0, exits = 0;
    for (int d : net.reachable_destinations(e)) (net.road(d).zone_entry ? spaces : exits)++;
    // No U-turns: an entrance reaches the other two exits, a space all three.
    EXPECT_EQ(exits, is_space ? 3 : 2) << net.road(e).name;
    if (!is_space) {
      EXPECT_EQ(spaces, 8) << net.road(e).name;
    }
  }
}

// Over random episodes: a space is the destination of at most one agent, entrance agents head
// for spaces, space agents for exits, and every space is released when its agent ends.
TEST(ParkingLot, SpaceNeverAssignedTwice) {
  Scene scene(parking());
  const RoadNetwork& net = scene.network();
  Rng rng(4);
  std::vector<AgentAction> actions;
  const StepResult* r = &scene.reset(4);
  RouteFollower follower(15.0);
  int released = 0;
  for (int t = 0; t < 1500; ++t) {
    if (r->episode_done) r = &scene.reset(50 + t);
    follower.act_all(scene, actions);
    for (auto& a : actions)
      if (rng.uniform() < 0.2) a.action.steering = static_cast<float>(rng.uniform(-1, 1));
    r = &scene.step(actions);
    std::multiset<int> targets;
    for (const auto& a : r->agents) {
      const AgentState* st = scene.agent(a.id);
      if (!st || !st->alive()) continue;
      const Road& dest = net.road(st->destination);
      const Road& origin = net.road((*st->route)[0]);
      if (origin.zone >= 0) {
        EXPECT_FALSE(dest.zone_entry) << "space agent sent to a space";
      } else {
        EXPECT_TRUE(dest.zone_entry) << "entrance agent sent to an exit";
      }
      if (dest.zone_entry) {
        targets.insert(dest.zone);
        EXPECT_EQ(parking_rules(scene).holder(dest.zone), a.id);
      }
    }
    for (int k = 0; k < 8; ++k) {
      ASSERT_LE(targets.count(k), 1u) << "space " << k + 1 << " assigned twice";
      const AgentId holder = parking_rules(scene).holder(k);
      if (holder >= 0) {
        const AgentState* st = scene.agent(holder);
        ASSERT_NE(st, nullptr) << "space " << k + 1 << " held by an agent that is gone";
        EXPECT_TRUE(st->alive());
      }
    }
    for (const auto& a : r->agents) released += a.done;
  }
  EXPECT_GT(released, 20);
}

TEST(ParkingLot, SuccessfulParkerFreesItsSpace) {
  Scene scene(parking(false));
  const RoadNetwork& net = scene.network();
  const int west_in = test::find_road(net, "west_in");
  RouteFollower follower(12.0);
  for (int k : {0, 3, 5, 7}) {
    ManualSpawn spawn{west_in, 0, 4.0, 0.0, 0.0, 0.0, net.zone_entry_road(k)};
    scene.reset(1, {&spawn, 1});
    EXPECT_EQ(parking_rules(scene).holder(k), 0);
    const auto end = test::drive_until_done(
        scene, 0, 600,
        [&](const Scene& s, std::vector<AgentAction>& a) { follower.act_all(s, a); });
    ASSERT_TRUE(end.has_value());
    EXPECT_EQ(end->info.termination, Termination::kSuccess)
        << "space " << k + 1 << ": " << termination_name(end->info.termination);
    EXPECT_EQ(end->reward, 10.0f);
    EXPECT_EQ(parking_rules(scene).holder(k), -1);
  }
}

TEST(ParkingLot, AgentLeavesItsSpaceForAnExit) {
  Scene scene(parking(false));
  const RoadNetwork& net = scene.network();
  const int out = test::find_road(net, "space_6_out");
  RouteFollower follower(12.0);
  for (const char* exit : {"west_out", "north_out", "south_out"}) {
    ManualSpawn spawn{out, 0, 4.0, 0.0, 0.0, 0.0, test::find_road(net, exit)};
    scene.reset(2, {&spawn, 1});
    const auto end = test::drive_until_done(
        scene, 0, 600,
        [&](const Scene& s, std::vector<AgentAction>& a) { follower.act_all(s, a); });
    ASSERT_TRUE(end.has_value());
    EXPECT_EQ(end->info.termination, Termination::kSuccess)
        << exit << ": " << termination_name(end->info.termination);
  }
}

TEST(ParkingLot, ReverseDrivingIsAllowed) {
  Scene scene(parking(false));
  const int west_in = test::find_road(scene.network(), "west_in");
  ManualSpawn spawn{west_in, 0, 14.0, 0.0, 0.0, 0.0, -1};
  scene.reset(3, {&spawn, 1});
  std::vector<AgentAction> back = {{0, {0.0f, -0.5f}}};
  for (int t = 0; t < 30; ++t) scene.step(back);  // the first 4 it falls onto its wheels
  const AgentStep& a = scene.last().agents[0];
  EXPECT_LT(a.info.x, 12.0);  // it moved backwards (west)
  EXPECT_GT(a.info.speed_kmh, 2.0);
  // Elsewhere negative throttle only brakes.
  SceneConfig c;
  c.scene = "roundabout";
  c.respawn = false;
  Scene other(c);
  ManualSpawn s2{test::find_road(other.network(), "west_in"), 0, 14.0, 0.0, 0.0, 0.0, -1};
  other.reset(3, {&s2, 1});
  for (int t = 0; t < 20; ++t) other.step(back);
  EXPECT_NEAR(other.last().agents[0].info.x, 14.0, 0.05);
}

}  // namespace
}  // namespace copo::sim
