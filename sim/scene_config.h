#pragma once
// Scene configuration: plain data with the spec's defaults. validate() names the bad field.
#include <cstdint>
#include <string>

namespace copo::sim {

// The versions of the scenes' road networks; a saved run keeps the one it was trained on.
//   1: as first built: merges and splits as one fanned road with broken lines, and the
//      Roundabout's entry and exit arcs lined like its arms.
//   2: MetaDrive 0.2.5's: merges and splits as separate curving lanes with no lines between
//      them, and the Roundabout's entry and exit arcs without lines but the kerb.
//   3: as 2, and the Bottleneck's and the Tollgate's westward exit is MetaDrive's destination
//      road, which ends 10 m before the map's edge (its first block's 10 m lead-in road follows
//      it); the Bottleneck's yellow line ends an agent (its cross_yellow_line_done).
inline constexpr int kLatestRoadNetwork = 3;

struct RewardConfig {
  double progress_weight = 1.0;  // per metre of progress along the reference lane
  double speed_weight = -1;      // times v_kmh / max_speed; -1: the scene's default (0.1,
                                 // 0 in the Tollgate)
  double success_reward = 10.0;
  double crash_penalty = 10.0;        // subtracted on a crash
  double out_of_road_penalty = 10.0;  // subtracted when leaving the road
};

struct SceneConfig {
  std::string scene = "roundabout";
  int num_agents = -1;         // -1: the scene's default (roundabout 40, intersection 30)
  int horizon = 1000;          // env steps; respawning stops here
  int max_agent_steps = 1000;  // an agent older than this ends with max_step
  int delay_done = 10;         // env steps a crashed / out-of-road vehicle stays as an obstacle
  double lidar_range = -1;     // -1: the scene's default (40 m)
  int lidar_rays = 72;
  int substeps = 5;          // physics substeps per env step
  double physics_dt = 0.02;  // seconds per substep
  bool respawn = true;
  // "fill_in_order": every free entry slot, in the order of spawn_slots(), with a small random
  // offset (this project's first rule). "one_random": at most one agent per env step, on a
  // uniformly random free entry slot, placed exactly on it (MetaDrive's rule, the default).
  std::string respawn_rule = "one_random";
  // Tollgate only: MetaDrive 0.2.5's task instead of the well-posed one. The "waited" flag of
  // respawned agents reads one counter that they all share, incremented by each of them inside
  // the booth block and reset at every respawn, and set only inside the block; leaving the block
  // early and hitting a booth end the agent without the -10 (its step reward instead).
  bool tollgate_metadrive_rules = false;
  // The ego state's steering value as MetaDrive 0.2.5 computes it: the steering in [-1, 1]
  // divided by 60, so nearly 0.5 always (sim.md's quirk). For policies trained there (the
  // authors' released checkpoints); ours learn with the real angle.
  bool metadrive_steering_obs = false;
  // MetaDrive 0.2.5's whole ego state as its StateObservation computes it: the steering quirk
  // above, the "previous action" entries holding the action before the last one (MetaDrive reads
  // the oldest entry of a two-action deque), and the lateral position on the lane positive to the
  // right. For the authors' checkpoints; learning does not depend on these conventions.
  bool metadrive_ego_obs = false;
  // Differences from MetaDrive 0.2.5 that older runs were trained with (from_saved_proto turns
  // them on for checkpoints that predate them); the defaults are MetaDrive's behaviour.
  // Vehicles placed at rest on their suspension, instead of dropped with the chassis floor at
  // HEIGHT / 2 + 1 m onto the ground (they move after about 0.45 s, and for the first 0.3 s are
  // above the lidar's plane).
  bool spawn_at_rest = false;
  // The lidar sees every vehicle body whatever its height, instead of those its plane (1.2 m
  // above the ground) cuts, as MetaDrive's ray test does.
  bool lidar_sees_every_height = false;
  // The side and lane-line detectors' ray 0 points ahead, instead of to the right (MetaDrive's
  // detectors start 90 degrees from the heading).
  bool detectors_start_ahead = false;
  // The spawn slots of each scene's first road start at its beginning, instead of 10 m in (where
  // MetaDrive's spawn road begins, after its 10 m lead-in road).
  bool spawn_slots_from_road_start = false;
  // Every vehicle with engine 800 N and brake 150 N per wheel, instead of MetaDrive's draw per
  // vehicle (engine 750-850 N, brake 80-180 N; VehicleParams).
  bool uniform_vehicles = false;
  // A continuous line is touched when a chassis corner crosses its centre, instead of its body's
  // edge 0.0375 m before it (MetaDrive's line bodies are 0.075 m wide).
  bool line_contact_at_centre = false;
  // The ego state's yaw rate from the body's heading change over the step, instead of from
  // headings one physics substep old at both ends, as MetaDrive's node heading lags its body's.
  bool yaw_rate_from_body = false;
  // The navigation's next checkpoint at the centre of the next road's end, instead of MetaDrive's
  // point: its navigation offsets both checkpoints from their road's lane 0 by the current
  // road's (lanes / 2 - 0.5) lane widths (base_navigation.py _get_info_for_checkpoint), which is
  // off the next road's centre where the two differ in lanes (the Bottleneck's merges).
  bool next_checkpoint_at_road_centre = false;
  // The road networks' version (kLatestRoadNetwork above); older runs read 1.
  int road_network_version = kLatestRoadNetwork;
  // Fraction of newly spawned vehicles that the rule-based driver controls (mixed populations:
  // they are seen and counted but are not learning agents).
  double idm_fraction = 0.0;
  RewardConfig reward;
  uint64_t seed = 0;
};

struct SceneSpec;

// Fills the -1 defaults from the scene's spec and checks every field; throws ConfigError
// naming the field ("scene.num_agents", "scene.horizon", ...).
SceneConfig resolve_scene_config(const SceneConfig& config);

// Applies one "key=value" setting, parsed against the config schema's scene section
// (sim/scene_section.h): keys are its field names ("lidar_range", "reward.success_reward"),
// "scene" for the scene's name and "seed". Throws ConfigError naming the field for an unknown
// key (listing the settable ones) or an unparsable value.
void apply_scene_override(SceneConfig& config, const std::string& key_value);

}  // namespace copo::sim
