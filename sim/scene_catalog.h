#pragma once
// The catalogue of scenes by name: each entry is an immutable road network plus the scene's
// defaults (agent count, lidar range). Networks are built once and shared.
#include <memory>
#include <string>
#include <vector>

#include "sim/road_network.h"

namespace copo::sim {

// Which values make up a scene's observation (sim.md section 3). The default is 91 values:
// 2 road-edge distances, 6 ego values, the lateral position, 10 navigation values, the lidar.
struct ObservationLayout {
  int side_rays = 0;  // > 0: a side detector (continuous lines) replaces the edge distances
  double side_range = 0.0;
  int lane_line_rays = 0;  // > 0: a lane-line detector replaces the lateral position
  double lane_line_range = 0.0;
  bool navigation = true;
  bool toll_flags = false;  // [inside the toll block, waited long enough]
  int dim(int lidar_rays) const {
    return (side_rays > 0 ? side_rays : 2) + 6 + (lane_line_rays > 0 ? lane_line_rays : 1) +
           (navigation ? 10 : 0) + lidar_rays + (toll_flags ? 2 : 0);
  }
};

// A static obstacle of the scene (toll booths): seen by the lidar, a crash when touched.
struct StaticBox {
  double x = 0, y = 0, heading = 0, length = 0, width = 0, height = 0;
};

struct TollRules {
  bool enabled = false;
  int wait_steps = 30;           // leaving the block earlier is out of road
  double speed_limit_kmh = 3.0;  // above it inside the block the dense reward is a penalty
  double overspeed_weight = 0.5;
};

struct SceneSpec {
  std::string name;
  int default_agents = 0;
  double lidar_range = 40.0;
  std::shared_ptr<const RoadNetwork> network;
  ObservationLayout observation;
  bool white_line_out_of_road = true;  // touching a continuous white line ends the agent
  double speed_reward_weight = 0.1;    // default of reward.speed_weight
  TollRules toll;
  bool allow_reverse = false;  // Parking Lot: negative throttle drives backwards
  std::vector<StaticBox> static_boxes;
};

// Names accepted by scene_spec().
inline constexpr double kLaneWidth = 3.5;

const std::vector<std::string>& scene_names();

// Throws ConfigError on field "scene" for an unknown name.
SceneSpec scene_spec(const std::string& name);

std::shared_ptr<const RoadNetwork> build_roundabout();
std::shared_ptr<const RoadNetwork> build_intersection();
std::shared_ptr<const RoadNetwork> build_bottleneck();
std::shared_ptr<const RoadNetwork> build_tollgate();
std::shared_ptr<const RoadNetwork> build_parking_lot();
std::vector<StaticBox> tollgate_booths(const RoadNetwork& tollgate);

// Builds one direction of a straight multi-lane corridor along x, section by section, for the
// Bottleneck and the Tollgate. Lane k sits at lateral slot k (0 next to the centre line
// y = -1.75; forward traffic below it, the opposite direction above); a section may move each
// lane from one slot to another (fans).
class CorridorBuilder {
 public:
  CorridorBuilder(RoadNetwork& net, int direction, const std::string& prefix)
      : net_(net), dir_(direction), prefix_(prefix) {}
  // Adds a road from x = x0 to x = x1 whose lane k runs from slot start_slot[k] to slot
  // end_slot[k], and connects it after the previous section.
  int section(const std::string& name, double x0, double x1, const std::vector<double>& start_slot,
              const std::vector<double>& end_slot, LineType left, LineType between, LineType right);

 private:
  Vec2 point(double x, double slot) const;
  RoadNetwork& net_;
  int dir_;
  std::string prefix_;
  int last_ = -1;
};

}  // namespace copo::sim
