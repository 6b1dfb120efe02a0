#include <gtest/gtest.h>

#include "common/config/config_error.h"
#include "common/logging.h"
#include "sim/scene.h"

namespace copo::sim {
namespace {

// Expects resolve_scene_config to fail on `field` with a message containing `text`.
void expect_config_error(const SceneConfig& c, const std::string& field, const std::string& text) {
  try {
    resolve_scene_config(c);
    FAIL() << "expected an error on " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field);
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(SceneConfig, DefaultsFromTheSpec) {
  SceneConfig c;
  c.scene = "roundabout";
  EXPECT_EQ(resolve_scene_config(c).num_agents, 40);
  EXPECT_EQ(resolve_scene_config(c).lidar_range, 40.0);
  c.scene = "intersection";
  EXPECT_EQ(resolve_scene_config(c).num_agents, 30);
  EXPECT_EQ(resolve_scene_config(c).horizon, 1000);
  EXPECT_EQ(resolve_scene_config(c).delay_done, 10);
}

TEST(SceneConfig, InvalidValuesNameTheField) {
  SceneConfig c;
  c.num_agents = 49;
  expect_config_error(c, "scene.num_agents", "spawn capacity 48");
  c = {};
  c.num_agents = 0;
  expect_config_error(c, "scene.num_agents", "at least 1");
  c = {};
  c.horizon = -5;
  expect_config_error(c, "scene.horizon", "positive");
  c = {};
  c.delay_done = -1;
  expect_config_error(c, "scene.delay_done", "-1");
  c = {};
  c.lidar_range = 0;
  expect_config_error(c, "scene.lidar_range", "(0, 500]");
  c = {};
  c.road_network_version = kLatestRoadNetwork + 1;
  expect_config_error(c, "scene.road_network_version", "must be in [1, ");
  c.road_network_version = 0;
  expect_config_error(c, "scene.road_network_version", "(got 0)");
  c = {};
  c.scene = "highway";
  expect_config_error(c, "scene", "unknown scene name 'highway'");
  c = {};
  c.reward.speed_weight = std::nan("");
  expect_config_error(c, "scene.reward.speed_weight", "finite");
  // The Scene constructor validates too.
  c = {};
  c.num_agents = 100;
  EXPECT_THROW(Scene{c}, ConfigError);
}

TEST(SceneConfig, Overrides) {
  SceneConfig c;
  apply_scene_override(c, "num_agents=12");
  apply_scene_override(c, "reward.success_reward=5.5");
  apply_scene_override(c, "respawn=false");
  EXPECT_EQ(c.num_agents, 12);
  EXPECT_DOUBLE_EQ(c.reward.success_reward, 5.5);
  EXPECT_FALSE(c.respawn);
  EXPECT_THROW(apply_scene_override(c, "num_agent=3"), ConfigError);
  EXPECT_THROW(apply_scene_override(c, "horizon=ten"), ConfigError);
  EXPECT_THROW(apply_scene_override(c, "horizon"), ConfigError);
  EXPECT_THROW(apply_scene_override(c, "respawn=yes"), ConfigError);
  try {
    apply_scene_override(c, "delay_done=3.5");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "scene.delay_done");
  }
}

TEST(Logging, LevelNames) {
  EXPECT_EQ(parse_log_level("debug", "x"), spdlog::level::debug);
  EXPECT_EQ(parse_log_level("warning", "x"), spdlog::level::warn);
  try {
    parse_log_level("loud", "COPO_LOG_LEVEL");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("COPO_LOG_LEVEL"), std::string::npos);
  }
}

}  // namespace
}  // namespace copo::sim
