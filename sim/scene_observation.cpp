// Observation assembly (sim.md section 3): 9 ego values, 10 navigation values, then the lidar.
// Everything is written straight into the caller's row, without allocation.
#include <algorithm>
#include <cmath>

#include "sim/scene.h"

namespace copo::sim {
namespace {

inline float unit(double v) { return static_cast<float>(std::clamp(v, 0.0, 1.0)); }

constexpr double kEdgeNorm = 18.0;      // (3 + 1) x 4.5 m
constexpr double kNaviDistance = 50.0;  // checkpoints are capped at 50 m
constexpr double kRadiusNorm = 60.0;    // largest curve radius of the block generator
constexpr double kAngleNorm = 135.0;    // degrees

// Radius, turn direction and arc angle of a lane, each mapped to [0, 1].
void lane_shape(const Lane& lane, int num_lanes, float* out) {
  if (!lane.is_arc()) {
    out[0] = 0.0f;
    out[1] = 0.5f;
    out[2] = 0.5f;
    return;
  }
  out[0] = unit(lane.radius() / (kRadiusNorm + num_lanes * lane.width()));
  const int clockwise = -lane.turn();  // +1 clockwise (right turn), -1 counter-clockwise
  out[1] = unit((clockwise + 1) * 0.5);
  out[2] = unit((lane.sweep() / kDegToRad / kAngleNorm + 1.0) * 0.5);
}

}  // namespace

void Scene::write_observation(const AgentState& a, float* out, int self_obstacle) const {
  const RoadNetwork& net = *network_;
  const VehicleParams& vp = physics_->params();
  const std::vector<int>& route = *a.route;
  const int road_id = a.current_route_road();
  const Road& road = net.road(road_id);
  const int ref_index = a.on_route ? a.lane : 0;
  const Lane& ref = road.lanes[ref_index];
  const Vec2 p{a.x, a.y};
  const LaneCoord lc = ref.local(p);
  const int n = static_cast<int>(road.lanes.size());
  const double w = ref.width();

  const ObservationLayout& layout = spec_.observation;
  float* o = out;

  // Ego state: road edges (or the side detector), 6 dynamic values, lateral position (or the
  // lane-line detector).
  // MetaDrive's side and lane-line detectors start 90 degrees to the right of the heading.
  const double detector_heading = config_.detectors_start_ahead ? a.heading : a.heading - 0.5 * kPi;
  if (layout.side_rays > 0) {
    side_detector_->scan(a.x, a.y, detector_heading, layout.side_rays, layout.side_range, o);
    o += layout.side_rays;
  } else {
    const double to_left = 0.5 * w + ref_index * w - lc.l;
    const double to_right = 0.5 * w + (n - 1 - ref_index) * w + lc.l;
    *o++ = unit(to_left / kEdgeNorm);
    *o++ = unit(to_right / kEdgeNorm);
  }
  // Alignment with the lane's right-hand normal: 0.5 when driving along the lane.
  const double lane_heading = ref.heading_at(std::clamp(lc.s, 0.0, ref.length()));
  *o++ = unit(std::cos(a.heading - (lane_heading - 0.5 * kPi)) * 0.5 + 0.5);
  *o++ = unit((a.speed_kmh + 1.0) / (vp.max_speed_kmh + 1.0));
  // The original divides a value in [-1, 1] by 60 (a quirk); we normalise the real angle, unless
  // asked for the original (policies trained in MetaDrive).
  const bool md = config_.metadrive_ego_obs;
  const double steer = a.steering / (vp.max_steer_deg * kDegToRad);
  *o++ = unit((((md || config_.metadrive_steering_obs) ? steer / 60.0 : steer) + 1.0) * 0.5);
  const float* prev = md ? a.action_before_last : a.last_action;
  *o++ = unit((prev[0] + 1.0) * 0.5);
  *o++ = unit((prev[1] + 1.0) * 0.5);
  const double turned = config_.yaw_rate_from_body ? a.heading - a.last_heading
                                                   : a.lagged_heading - a.last_lagged_heading;
  *o++ = unit(std::abs(wrap_angle(turned)) / 0.1);
  if (layout.lane_line_rays > 0) {
    lane_line_detector_->scan(a.x, a.y, detector_heading, layout.lane_line_rays,
                              layout.lane_line_range, o);
    o += layout.lane_line_rays;
  } else {
    // Our lane coordinate is positive to the left; MetaDrive's is positive to the right.
    *o++ = unit(((md ? -lc.l : lc.l) * 2.0 / 4.5 + 1.0) * 0.5);
  }

  // Navigation: the centre of the current route road's end and of the next road's end.
  if (layout.navigation) {
    const Vec2 fwd = unit_vector(a.heading);
    const Vec2 right{fwd.y, -fwd.x};
    const int next_road =
        a.route_pos + 1 < static_cast<int>(route.size()) ? route[a.route_pos + 1] : road_id;
    const int checkpoints[2] = {road_id, next_road};
    // MetaDrive offsets the next checkpoint as the current road's centre is offset.
    const int lanes_now = static_cast<int>(road.lanes.size());
    const Vec2 next_point =
        config_.next_checkpoint_at_road_centre
            ? road_checkpoint_[next_road]
            : road_end_[next_road] + road_end_across_[next_road] * (0.5 * lanes_now - 0.5);
    for (int c = 0; c < 2; ++c) {
      Vec2 d = (c == 0 ? road_checkpoint_[road_id] : next_point) - p;
      const double dn = d.norm();
      if (dn > kNaviDistance) d = d * (kNaviDistance / dn);
      o[0] = unit((d.dot(fwd) / kNaviDistance + 1.0) * 0.5);
      o[1] = unit((d.dot(right) / kNaviDistance + 1.0) * 0.5);
      const Road& r = net.road(checkpoints[c]);
      lane_shape(c == 0 ? ref : r.lanes[0], static_cast<int>(r.lanes.size()), o + 2);
      o += 5;
    }
  }

  // Lidar over every body in the world (booths, alive vehicles, obstacles) but the ego.
  lidar_.scan(a.x, a.y, a.heading, obstacles_, self_obstacle, o);
  o += lidar_.num_rays();

  if (layout.rule_values > 0) {
    rules_->write_observation(a, o);
    o += layout.rule_values;
  }
}

}  // namespace copo::sim
