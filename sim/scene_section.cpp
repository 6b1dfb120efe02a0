#include "sim/scene_section.h"

namespace copo::sim {

proto::SceneSection to_section(const SceneConfig& c) {
  proto::SceneSection s;
  s.set_name(c.scene);
  s.set_num_agents(c.num_agents);
  s.set_horizon(c.horizon);
  s.set_max_agent_steps(c.max_agent_steps);
  s.set_delay_done(c.delay_done);
  s.set_idm_fraction(c.idm_fraction);
  s.set_respawn(c.respawn);
  s.set_respawn_rule(c.respawn_rule);
  s.set_tollgate_metadrive_rules(c.tollgate_metadrive_rules);
  s.set_metadrive_steering_obs(c.metadrive_steering_obs);
  s.set_metadrive_ego_obs(c.metadrive_ego_obs);
  s.set_spawn_at_rest(c.spawn_at_rest);
  s.set_lidar_sees_every_height(c.lidar_sees_every_height);
  s.set_detectors_start_ahead(c.detectors_start_ahead);
  s.set_spawn_slots_from_road_start(c.spawn_slots_from_road_start);
  s.set_uniform_vehicles(c.uniform_vehicles);
  s.set_line_contact_at_centre(c.line_contact_at_centre);
  s.set_yaw_rate_from_body(c.yaw_rate_from_body);
  s.set_road_network_version(c.road_network_version);
  s.set_lidar_range(c.lidar_range);
  s.set_lidar_rays(c.lidar_rays);
  s.set_substeps(c.substeps);
  s.set_physics_dt(c.physics_dt);
  auto* r = s.mutable_reward();
  r->set_progress_weight(c.reward.progress_weight);
  r->set_speed_weight(c.reward.speed_weight);
  r->set_success_reward(c.reward.success_reward);
  r->set_crash_penalty(c.reward.crash_penalty);
  r->set_out_of_road_penalty(c.reward.out_of_road_penalty);
  return s;
}

void apply_section(const proto::SceneSection& s, SceneConfig& c) {
  if (s.has_name()) c.scene = s.name();
  if (s.has_num_agents()) c.num_agents = s.num_agents();
  if (s.has_horizon()) c.horizon = s.horizon();
  if (s.has_max_agent_steps()) c.max_agent_steps = s.max_agent_steps();
  if (s.has_delay_done()) c.delay_done = s.delay_done();
  if (s.has_idm_fraction()) c.idm_fraction = s.idm_fraction();
  if (s.has_respawn()) c.respawn = s.respawn();
  if (s.has_respawn_rule()) c.respawn_rule = s.respawn_rule();
  if (s.has_tollgate_metadrive_rules()) c.tollgate_metadrive_rules = s.tollgate_metadrive_rules();
  if (s.has_metadrive_steering_obs()) c.metadrive_steering_obs = s.metadrive_steering_obs();
  if (s.has_metadrive_ego_obs()) c.metadrive_ego_obs = s.metadrive_ego_obs();
  if (s.has_spawn_at_rest()) c.spawn_at_rest = s.spawn_at_rest();
  if (s.has_lidar_sees_every_height()) c.lidar_sees_every_height = s.lidar_sees_every_height();
  if (s.has_detectors_start_ahead()) c.detectors_start_ahead = s.detectors_start_ahead();
  if (s.has_spawn_slots_from_road_start())
    c.spawn_slots_from_road_start = s.spawn_slots_from_road_start();
  if (s.has_uniform_vehicles()) c.uniform_vehicles = s.uniform_vehicles();
  if (s.has_line_contact_at_centre()) c.line_contact_at_centre = s.line_contact_at_centre();
  if (s.has_yaw_rate_from_body()) c.yaw_rate_from_body = s.yaw_rate_from_body();
  if (s.has_road_network_version()) c.road_network_version = s.road_network_version();
  if (s.has_lidar_range()) c.lidar_range = s.lidar_range();
  if (s.has_lidar_rays()) c.lidar_rays = s.lidar_rays();
  if (s.has_substeps()) c.substeps = s.substeps();
  if (s.has_physics_dt()) c.physics_dt = s.physics_dt();
  if (!s.has_reward()) return;
  const proto::RewardSection& r = s.reward();
  if (r.has_progress_weight()) c.reward.progress_weight = r.progress_weight();
  if (r.has_speed_weight()) c.reward.speed_weight = r.speed_weight();
  if (r.has_success_reward()) c.reward.success_reward = r.success_reward();
  if (r.has_crash_penalty()) c.reward.crash_penalty = r.crash_penalty();
  if (r.has_out_of_road_penalty()) c.reward.out_of_road_penalty = r.out_of_road_penalty();
}

}  // namespace copo::sim
