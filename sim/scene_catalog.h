#pragma once
// The catalogue of scenes by name. Each scene is a plug-in (one file in sim/scenes/) that
// registers itself: its road network builder, its defaults, its observation layout and its rule
// hooks. Networks are immutable, built once and shared.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/road_network.h"
#include "sim/scene_rules.h"

namespace copo::sim {

struct SceneConfig;

// Which values make up a scene's observation (sim.md section 3). The default is 91 values:
// 2 road-edge distances, 6 ego values, the lateral position, 10 navigation values, the lidar.
struct ObservationLayout {
  int side_rays = 0;  // > 0: a side detector (continuous lines) replaces the edge distances
  double side_range = 0.0;
  int lane_line_rays = 0;  // > 0: a lane-line detector replaces the lateral position
  double lane_line_range = 0.0;
  bool navigation = true;
  int rule_values = 0;  // written by the scene's rules after the lidar (Tollgate: 2 flags)
  int dim(int lidar_rays) const {
    return (side_rays > 0 ? side_rays : 2) + 6 + (lane_line_rays > 0 ? lane_line_rays : 1) +
           (navigation ? 10 : 0) + lidar_rays + rule_values;
  }
};

// A static obstacle of the scene (toll booths): seen by the lidar, a crash when touched.
struct StaticBox {
  double x = 0, y = 0, heading = 0, length = 0, width = 0, height = 0;
};

// What a scene plug-in registers: its road network builder, its spec and its rule hooks.
struct SceneSpec {
  std::string name;
  int order = 0;  // position in scene_names() (the paper's order)
  int default_agents = 0;
  double lidar_range = 40.0;
  ObservationLayout observation;
  int observation_size = 0;  // the documented size at 72 lidar rays; checked at registration
  bool white_line_out_of_road = true;  // touching a continuous white line ends the agent
  // What ends an agent as out of road from road network version 2: MetaDrive 0.2.5's rule for
  // this scene (its environment's _is_out_of_road). Version 1: the yellow line, the white line
  // as white_line_out_of_road says, and leaving every lane.
  struct OutOfRoad {
    bool yellow_line = true, white_line = true, off_lanes = true, sidewalk = true;
    // The yellow line ends an agent from this version (the Bottleneck's version 2 missed it).
    int yellow_line_from_version = 2;
  } metadrive_out_of_road;
  double speed_reward_weight = 0.1;      // default of reward.speed_weight
  bool allow_reverse = false;            // Parking Lot: negative throttle drives backwards
  bool metadrive_rules_variant = false;  // accepts tollgate_metadrive_rules
  // Filled in by scene_spec() for the version asked for: each version's network is built once,
  // on first use, and shared.
  std::shared_ptr<const RoadNetwork> network;
  std::vector<StaticBox> static_boxes;
  // Set by the plug-in: the network of a version in [1, kLatestRoadNetwork]
  // (sim/scene_config.h); a scene that a version does not change builds the same network.
  std::function<std::shared_ptr<const RoadNetwork>(int version)> build_network;
  std::function<std::vector<StaticBox>(const RoadNetwork&)> build_static_boxes;  // optional
  // The scene's rule hooks for one Scene instance; empty: the generic rules.
  std::function<std::unique_ptr<SceneRules>(const SceneConfig&)> make_rules;
};

inline constexpr double kLaneWidth = 3.5;

// Registers a scene plug-in; a scene file defines one static SceneRegistration. Throws
// std::logic_error on a duplicate name or a layout that disagrees with observation_size.
struct SceneRegistration {
  explicit SceneRegistration(SceneSpec spec);
};

// The registered names, in their order.
std::vector<std::string> scene_names();

// Throws ConfigError on field "scene" for an unknown name. `road_network_version`: see
// kLatestRoadNetwork (sim/scene_config.h); ConfigError outside [1, kLatestRoadNetwork].
SceneSpec scene_spec(const std::string& name, int road_network_version);
SceneSpec scene_spec(const std::string& name);  // the latest network

}  // namespace copo::sim
