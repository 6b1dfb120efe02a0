#include "sim/scene_catalog.h"

#include <mutex>

#include "common/config/config_error.h"

namespace copo::sim {

const std::vector<std::string>& scene_names() {
  static const std::vector<std::string> kNames = {"roundabout", "intersection", "tollgate",
                                                  "bottleneck", "parking_lot"};
  return kNames;
}

SceneSpec scene_spec(const std::string& name) {
  // Networks are immutable, so one shared copy per kind serves every scene instance.
  static std::mutex mu;
  static std::shared_ptr<const RoadNetwork> roundabout, intersection, tollgate, bottleneck, parking;
  std::lock_guard<std::mutex> lock(mu);
  SceneSpec spec;
  spec.name = name;
  if (name == "roundabout") {
    if (!roundabout) roundabout = build_roundabout();
    spec.default_agents = 40;
    spec.network = roundabout;
    return spec;
  }
  if (name == "intersection") {
    if (!intersection) intersection = build_intersection();
    spec.default_agents = 30;
    spec.network = intersection;
    return spec;
  }
  if (name == "bottleneck") {
    if (!bottleneck) bottleneck = build_bottleneck();
    spec.default_agents = 20;
    spec.network = bottleneck;
    spec.observation.side_rays = 4;
    spec.observation.side_range = 50.0;
    spec.observation.lane_line_rays = 4;
    spec.observation.lane_line_range = 20.0;
    return spec;
  }
  if (name == "parking_lot") {
    if (!parking) parking = build_parking_lot();
    spec.default_agents = 10;
    spec.network = parking;
    // Out of road: off every lane, the yellow line or the sidewalk; the white lines of the
    // aisle and the spaces are crossed on the way in and out.
    spec.white_line_out_of_road = false;
    spec.allow_reverse = true;
    return spec;
  }
  if (name == "tollgate") {
    if (!tollgate) tollgate = build_tollgate();
    spec.default_agents = 40;
    spec.network = tollgate;
    spec.lidar_range = 20.0;
    spec.observation.side_rays = 72;
    spec.observation.side_range = 20.0;
    spec.observation.lane_line_rays = 4;
    spec.observation.lane_line_range = 20.0;
    spec.observation.navigation = false;
    spec.observation.toll_flags = true;
    // Out of road in the Tollgate is the sidewalk or the yellow line; the continuous white
    // lines of the toll block only keep vehicles in their lanes.
    spec.white_line_out_of_road = false;
    spec.speed_reward_weight = 0.0;
    spec.toll.enabled = true;
    spec.static_boxes = tollgate_booths(*tollgate);
    return spec;
  }
  std::string known;
  for (const auto& n : scene_names()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("scene", "unknown scene name '" + name + "' (known: " + known + ")");
}

}  // namespace copo::sim
