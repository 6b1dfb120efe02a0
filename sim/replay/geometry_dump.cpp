#include "sim/replay/geometry_dump.h"

#include <cmath>
#include <cstdio>

#include "sim/replay/metadrive_frame.h"
#include "sim/scene_catalog.h"

namespace copo::sim::replay {
namespace {

// MetaDrive's LineType names. Its lateral axis is mirrored against ours, but its line_types[0]
// is the driver's left line as our left_line is, so the order maps directly.
const char* line_name(LineType t) {
  switch (t) {
    case LineType::kNone:
      return "none";
    case LineType::kBroken:
      return "broken";
    case LineType::kContinuousWhite:
      return "continuous_white";
    case LineType::kContinuousYellow:
      return "continuous_yellow";
    case LineType::kSide:
      return "side";
  }
  return "?";
}

}  // namespace

std::string geometry_json(const SceneConfig& config) {
  const std::string& scene = config.scene;
  const SceneSpec spec = scene_spec(scene, config.road_network_version);
  const RoadNetwork& net = *spec.network;
  std::string s = "{\"scene\": \"" + scene + "\", \"lanes\": [";
  char buf[512];
  bool first_lane = true;
  for (const Road& road : net.roads()) {
    for (size_t li = 0; li < road.lanes.size(); ++li) {
      const Lane& lane = road.lanes[li];
      s += first_lane ? "" : ", ";
      first_lane = false;
      std::snprintf(buf, sizeof buf,
                    "{\"road\": \"%s\", \"lane\": %zu, \"width\": %.6g, \"length\": %.6g, "
                    "\"left_line\": \"%s\", \"right_line\": \"%s\", \"spawn\": %s, ",
                    road.name.c_str(), li, lane.width(), lane.length(), line_name(lane.left_line),
                    line_name(lane.right_line), road.spawn ? "true" : "false");
      s += buf;
      // The exact shape, in MetaDrive's frame, for distances without sampling error.
      if (lane.is_arc()) {
        const Pose2 c = to_metadrive(lane.center().x, lane.center().y, 0.0);
        std::snprintf(buf, sizeof buf,
                      "\"type\": \"arc\", \"center\": [%.6f, %.6f], \"radius\": %.6f, ", c.x, c.y,
                      lane.radius());
      } else {
        const Pose2 a = to_metadrive(lane.start().x, lane.start().y, lane.heading_at(0));
        const Pose2 b = to_metadrive(lane.end().x, lane.end().y, 0.0);
        std::snprintf(buf, sizeof buf,
                      "\"type\": \"straight\", \"start\": [%.6f, %.6f], \"end\": [%.6f, %.6f], ",
                      a.x, a.y, b.x, b.y);
      }
      s += buf;
      s += "\"centerline\": [";
      const int n = std::max(1, static_cast<int>(std::ceil(lane.length())));
      for (int k = 0; k <= n; ++k) {
        const double at = std::min(lane.length(), static_cast<double>(k));
        const Vec2 p = lane.position(at);
        const Pose2 md = to_metadrive(p.x, p.y, lane.heading_at(at));
        std::snprintf(buf, sizeof buf, "%s[%.4f, %.4f, %.4f, %.5f]", k ? ", " : "", at, md.x, md.y,
                      md.heading);
        s += buf;
      }
      s += "]}";
    }
  }
  s += "], \"spawn_slots\": [";
  bool first_slot = true;
  for (const SpawnSlot& slot : net.spawn_slots(config.spawn_slots_from_road_start)) {
    const Lane& lane = net.road(slot.road).lanes[slot.lane];
    const Vec2 p = lane.position(slot.s);
    const Pose2 md = to_metadrive(p.x, p.y, lane.heading_at(slot.s));
    std::snprintf(buf, sizeof buf,
                  "%s{\"road\": \"%s\", \"lane\": %d, \"index\": %d, \"position\": [%.4f, %.4f], "
                  "\"heading\": %.5f}",
                  first_slot ? "" : ", ", net.road(slot.road).name.c_str(), slot.lane, slot.index,
                  md.x, md.y, md.heading);
    s += buf;
    first_slot = false;
  }
  s += "]}";
  return s;
}

}  // namespace copo::sim::replay
