#pragma once
// The catalogue of scenes by name: each entry is an immutable road network plus the scene's
// defaults (agent count, lidar range). Networks are built once and shared.
#include <memory>
#include <string>
#include <vector>

#include "sim/road_network.h"

namespace copo::sim {

struct SceneSpec {
  std::string name;
  int default_agents = 0;
  double lidar_range = 40.0;
  std::shared_ptr<const RoadNetwork> network;
};

// Names accepted by scene_spec().
const std::vector<std::string>& scene_names();

// Throws ConfigError on field "scene" for an unknown name.
SceneSpec scene_spec(const std::string& name);

std::shared_ptr<const RoadNetwork> build_roundabout();
std::shared_ptr<const RoadNetwork> build_intersection();

inline constexpr double kLaneWidth = 3.5;

}  // namespace copo::sim
