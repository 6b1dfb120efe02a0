#pragma once
// Trajectory plot of a window of consecutive env steps over the road network: every vehicle's
// positions as dots in its own hue, light for the oldest (past) to dark for the newest (future);
// the vehicles at the window's centre step (the moment shown) outlined; obstacles (crashed / out
// of road) drawn red and crossed out, as in the top-down view.
#include <string>
#include <vector>

#include "sim/road_network.h"
#include "sim/scene.h"

namespace copo::render {

// What Scene::vehicles() returned after each step of the window, oldest first.
struct TrajectoryWindow {
  std::vector<std::vector<sim::VehicleView>> snapshots;
  int first_step = 0;    // the episode step of snapshots.front() (for the caption)
  int centre_index = 0;  // the snapshot shown as "now"
};

struct TrajectoryOptions {
  int width_px = 1600;  // the height follows the scene's aspect ratio
  double margin_m = 6.0;
  double dot_radius_m = 0.35;  // a car at 30 km/h moves 0.83 m a step: dots stay apart
  bool draw_ids = false;       // agent ids next to the vehicles of the centre step
};

// Writes the PNG; throws std::invalid_argument for an empty window or a centre outside it, and
// std::runtime_error naming the path when it cannot be written.
void render_trajectory_png(const sim::RoadNetwork& network, const TrajectoryWindow& window,
                           const std::string& path, const TrajectoryOptions& options = {});

}  // namespace copo::render
