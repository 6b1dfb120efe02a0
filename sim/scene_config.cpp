#include "sim/scene_config.h"

#include <charconv>
#include <cmath>

#include "common/config/config_error.h"
#include "common/config/proto_fields.h"
#include "sim/scene_catalog.h"
#include "sim/scene_section.h"

namespace copo::sim {
namespace {

void require(bool ok, const std::string& field, const std::string& message) {
  if (!ok) throw ConfigError("scene." + field, message);
}

template <typename T>
T parse_number(const std::string& key, const std::string& text) {
  T value{};
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end)
    throw ConfigError("scene." + key, "cannot parse '" + text + "' as a number");
  return value;
}

}  // namespace

SceneConfig resolve_scene_config(const SceneConfig& in) {
  SceneConfig c = in;
  require(c.road_network_version >= 1 && c.road_network_version <= kLatestRoadNetwork,
          "road_network_version",
          "must be in [1, " + std::to_string(kLatestRoadNetwork) + "] (got " +
              std::to_string(c.road_network_version) + ")");
  const SceneSpec spec = scene_spec(c.scene, c.road_network_version);  // throws on an unknown name
  if (c.num_agents == -1) c.num_agents = spec.default_agents;
  if (c.lidar_range == -1) c.lidar_range = spec.lidar_range;
  if (c.reward.speed_weight == -1) c.reward.speed_weight = spec.speed_reward_weight;
  const int capacity = spec.network->spawn_capacity();
  require(c.num_agents >= 1, "num_agents",
          "must be at least 1 (got " + std::to_string(c.num_agents) + ")");
  require(c.num_agents <= capacity, "num_agents",
          std::to_string(c.num_agents) + " exceeds the spawn capacity " + std::to_string(capacity) +
              " of " + c.scene);
  require(c.horizon >= 1, "horizon", "must be positive (got " + std::to_string(c.horizon) + ")");
  require(c.max_agent_steps >= 1, "max_agent_steps",
          "must be positive (got " + std::to_string(c.max_agent_steps) + ")");
  require(c.respawn_rule == "fill_in_order" || c.respawn_rule == "one_random", "respawn_rule",
          "must be fill_in_order or one_random, got '" + c.respawn_rule + "'");
  require(!c.tollgate_metadrive_rules || spec.metadrive_rules_variant, "tollgate_metadrive_rules",
          "applies to the tollgate only (this scene is " + c.scene + ")");
  require(c.delay_done >= 0, "delay_done",
          "must be zero or positive (got " + std::to_string(c.delay_done) + ")");
  require(std::isfinite(c.lidar_range) && c.lidar_range > 0 && c.lidar_range <= 500, "lidar_range",
          "must be in (0, 500] metres (got " + std::to_string(c.lidar_range) + ")");
  require(c.lidar_rays >= 1 && c.lidar_rays <= 512, "lidar_rays",
          "must be in [1, 512] (got " + std::to_string(c.lidar_rays) + ")");
  require(c.substeps >= 1 && c.substeps <= 100, "substeps", "must be in [1, 100]");
  require(std::isfinite(c.physics_dt) && c.physics_dt > 0 && c.physics_dt <= 0.1, "physics_dt",
          "must be in (0, 0.1] seconds");
  require(std::isfinite(c.idm_fraction) && c.idm_fraction >= 0.0 && c.idm_fraction <= 1.0,
          "idm_fraction", "must be in [0, 1] (got " + std::to_string(c.idm_fraction) + ")");
  const RewardConfig& r = c.reward;
  for (auto [name, v] : {std::pair{"reward.progress_weight", r.progress_weight},
                         {"reward.speed_weight", r.speed_weight},
                         {"reward.success_reward", r.success_reward},
                         {"reward.crash_penalty", r.crash_penalty},
                         {"reward.out_of_road_penalty", r.out_of_road_penalty}}) {
    require(std::isfinite(v), name, "must be a finite number");
  }
  return c;
}

void apply_scene_override(SceneConfig& c, const std::string& key_value) {
  const auto eq = key_value.find('=');
  const std::string key = key_value.substr(0, eq);
  // The scene's seed is the one setting outside the schema (experiments derive it per scene).
  if (eq != std::string::npos && key == "seed") {
    c.seed = parse_number<uint64_t>(key, key_value.substr(eq + 1));
    return;
  }
  proto::SceneSection section = to_section(c);
  try {
    set_field(section, key == "scene" ? "name" + key_value.substr(eq) : key_value);
  } catch (const ConfigError& e) {
    // Scene tools name the section's fields as the experiment does: "scene.lidar_range".
    throw ConfigError("scene." + e.field(), std::string(e.what()).substr(e.field().size() + 2));
  }
  apply_section(section, c);
}

}  // namespace copo::sim
