// A scene plug-in defined entirely in this file: a straight two-lane corridor with a slow zone
// in the middle, whose rules replace the dense reward above 20 km/h there and append one
// observation value (inside the zone). Being registered, it also runs through the whole
// conformance suite and the rule-based driver's tests of this binary.
#include <gtest/gtest.h>

#include <algorithm>

#include "sim/idm_driver.h"
#include "sim/scene.h"
#include "sim/scenes/corridor.h"
#include "test_util.h"

namespace copo::sim {
namespace {

constexpr int kSlowZone = 0;
constexpr double kZoneLimitKmh = 20.0;
constexpr float kZonePenalty = -0.1f;

class SlowZoneRules : public SceneRules {
 public:
  bool dense_reward(const AgentState& a, double, float& reward) const override {
    if (!in_zone(a) || a.speed_kmh <= kZoneLimitKmh) return false;
    reward = kZonePenalty;
    return true;
  }
  void write_observation(const AgentState& a, float* out) const override {
    out[0] = in_zone(a) ? 1.0f : 0.0f;
  }
  bool slow_approach(const Road& road) const override { return road.zone == kSlowZone; }
  static bool in_zone(const AgentState& a) {
    return a.on_route && a.road >= 0 && zone_of_road_[a.road] == kSlowZone;
  }
  static inline std::vector<int> zone_of_road_;
};

std::shared_ptr<const RoadNetwork> build_test_corridor() {
  auto net = std::make_shared<RoadNetwork>("test_corridor");
  const auto Y = LineType::kContinuousYellow, W = LineType::kContinuousWhite;
  const auto B = LineType::kBroken;
  const std::vector<double> two{0, 1};
  for (int dir : {+1, -1}) {
    auto x = [&](double along) { return dir > 0 ? along : 150.0 - along; };
    CorridorBuilder c(*net, dir, dir > 0 ? "east_" : "west_");
    const int entry = c.section("entry", x(0), x(60), two, two, Y, B, W);
    const int slow = c.section("slow", x(60), x(90), two, two, Y, B, W);
    const int exit = c.section("exit", x(90), x(150), two, two, Y, B, W);
    net->mutable_road(entry).spawn = true;
    net->mutable_road(slow).zone = kSlowZone;
    net->mutable_road(exit).destination = true;
  }
  net->finalize();
  SlowZoneRules::zone_of_road_.clear();
  for (const Road& r : net->roads()) SlowZoneRules::zone_of_road_.push_back(r.zone);
  return net;
}

SceneSpec test_corridor_spec() {
  SceneSpec spec;
  spec.name = "test_corridor";
  spec.order = 100;
  spec.default_agents = 16;
  spec.observation.rule_values = 1;
  spec.observation_size = 92;
  spec.build_network = [](int) { return build_test_corridor(); };
  spec.make_rules = [](const SceneConfig&) { return std::make_unique<SlowZoneRules>(); };
  return spec;
}

const SceneRegistration kRegistration(test_corridor_spec());

TEST(ScenePlugin, RegistersByNameInItsOrderWithItsDefaults) {
  const std::vector<std::string> names = scene_names();
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), "roundabout");
  EXPECT_EQ(names.back(), "test_corridor");
  SceneConfig c;
  c.scene = "test_corridor";
  Scene scene(c);
  EXPECT_EQ(scene.config().num_agents, 16);
  EXPECT_EQ(scene.obs_dim(), 92);
  EXPECT_EQ(scene.lidar_offset(), 92 - 72 - 1);
}

TEST(ScenePlugin, ADuplicateOrAnInconsistentRegistrationIsRefused) {
  EXPECT_THROW(SceneRegistration{test_corridor_spec()}, std::logic_error);
  SceneSpec wrong = test_corridor_spec();
  wrong.name = "test_corridor_wrong_size";
  wrong.observation_size = 91;
  EXPECT_THROW(SceneRegistration{wrong}, std::logic_error);
}

// The rule hooks reach the observation and the reward: an IDM-driven agent crossing the zone
// reads 1 in its last value exactly while inside, and gets the zone's penalty when fast there.
TEST(ScenePlugin, RuleHooksWriteTheObservationAndTheReward) {
  SceneConfig c;
  c.scene = "test_corridor";
  c.respawn = false;
  Scene scene(c);
  const int entry = test::find_road(scene.network(), "east_entry");
  ManualSpawn spawn{entry, 0, 40.0, 0.0, 0.0, 30.0 / 3.6, -1};
  scene.reset(3, {&spawn, 1});
  IdmParams fast;
  fast.target_kmh = 40.0;
  fast.creep_kmh = 40.0;  // do not slow down for the zone: we want the penalty
  IdmDriver idm(fast);
  std::vector<AgentAction> acts;
  int inside = 0, penalised = 0;
  bool ended = false;
  for (int t = 0; t < 400 && !ended; ++t) {
    idm.act_all(scene, acts);
    for (const AgentStep& a : scene.step(acts).agents) {
      ended |= a.done;
      if (a.done) continue;
      const AgentState* st = scene.agent(a.id);
      ASSERT_NE(st, nullptr);
      const bool zone = SlowZoneRules::in_zone(*st);
      EXPECT_EQ(a.obs[scene.obs_dim() - 1], zone ? 1.0f : 0.0f) << "step " << t;
      inside += zone;
      if (zone && st->speed_kmh > kZoneLimitKmh) {
        EXPECT_EQ(a.reward, kZonePenalty);
        ++penalised;
      } else {
        EXPECT_NE(a.reward, kZonePenalty);
      }
    }
  }
  EXPECT_TRUE(ended);
  EXPECT_GT(inside, 5);
  EXPECT_GT(penalised, 0);
}

}  // namespace
}  // namespace copo::sim
