#include "sim/scene_section.h"

// The scene section's fields that map one to one onto SceneConfig members of the same name (the
// section's `name` is SceneConfig::scene), and the reward subsection's onto RewardConfig's.
// clang-format off
#define COPO_SCENE_FIELDS(X) \
  X(num_agents) \
  X(horizon) \
  X(max_agent_steps) \
  X(delay_done) \
  X(idm_fraction) \
  X(respawn) \
  X(respawn_rule) \
  X(tollgate_metadrive_rules) \
  X(metadrive_steering_obs) \
  X(metadrive_ego_obs) \
  X(spawn_at_rest) \
  X(lidar_sees_every_height) \
  X(detectors_start_ahead) \
  X(spawn_slots_from_road_start) \
  X(uniform_vehicles) \
  X(line_contact_at_centre) \
  X(yaw_rate_from_body) \
  X(next_checkpoint_at_road_centre) \
  X(road_network_version) \
  X(lidar_range) \
  X(lidar_rays) \
  X(substeps) \
  X(physics_dt)
#define COPO_REWARD_FIELDS(X) \
  X(progress_weight) \
  X(speed_weight) \
  X(success_reward) \
  X(crash_penalty) \
  X(out_of_road_penalty)
// clang-format on

namespace copo::sim {

proto::SceneSection to_section(const SceneConfig& c) {
  proto::SceneSection s;
  s.set_name(c.scene);
#define COPO_TO(name) s.set_##name(c.name);
  COPO_SCENE_FIELDS(COPO_TO)
#undef COPO_TO
  auto* r = s.mutable_reward();
#define COPO_TO(name) r->set_##name(c.reward.name);
  COPO_REWARD_FIELDS(COPO_TO)
#undef COPO_TO
  return s;
}

void apply_section(const proto::SceneSection& s, SceneConfig& c) {
  if (s.has_name()) c.scene = s.name();
#define COPO_FROM(name) \
  if (s.has_##name()) c.name = s.name();
  COPO_SCENE_FIELDS(COPO_FROM)
#undef COPO_FROM
  if (!s.has_reward()) return;
  const proto::RewardSection& r = s.reward();
#define COPO_FROM(name) \
  if (r.has_##name()) c.reward.name = r.name();
  COPO_REWARD_FIELDS(COPO_FROM)
#undef COPO_FROM
}

}  // namespace copo::sim
