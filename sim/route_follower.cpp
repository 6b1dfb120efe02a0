#include "sim/route_follower.h"

#include <algorithm>
#include <cmath>

namespace copo::sim {

Action RouteFollower::act(const Scene& scene, AgentId id) const {
  const AgentState* a = scene.agent(id);
  if (!a || !a->alive()) return {};
  const RoadNetwork& net = scene.network();
  const std::vector<int>& route = *a->route;
  int pos = a->route_pos;
  const int lane_index = a->on_route ? a->lane : 0;
  const Lane* lane = &net.road(route[pos]).lanes[lane_index];
  // A shorter look-ahead at low speed keeps tight turns from cutting the corner.
  const double lookahead = std::clamp(2.0 + 0.5 * a->speed_kmh / 3.6, 2.5, lookahead_);
  double s = lane->local({a->x, a->y}).s + lookahead;
  // Walk the look-ahead point onto the following route roads (same lane index).
  while (s > lane->length() && pos + 1 < static_cast<int>(route.size())) {
    s -= lane->length();
    ++pos;
    const Road& r = net.road(route[pos]);
    lane = &r.lanes[std::min<int>(lane_index, static_cast<int>(r.lanes.size()) - 1)];
  }
  const Vec2 target = lane->position(s);
  // Slow down for curves on this road and the next: lateral acceleration of at most 3 m/s^2.
  double target_kmh = target_kmh_;
  for (int k = a->route_pos;
       k <= std::min<int>(a->route_pos + 1, static_cast<int>(route.size()) - 1); ++k) {
    const Road& r = net.road(route[k]);
    const Lane& ln = r.lanes[std::min<int>(lane_index, static_cast<int>(r.lanes.size()) - 1)];
    if (!ln.is_arc()) continue;
    if (k > a->route_pos) {
      const Lane& here = net.road(route[a->route_pos]).lanes[lane_index];
      if (here.length() - here.local({a->x, a->y}).s > 20.0) continue;  // curve still far away
    }
    target_kmh = std::min(target_kmh, 3.6 * std::sqrt(3.0 * ln.radius()));
  }
  const Vec2 d = target - Vec2{a->x, a->y};
  const double alpha = wrap_angle(std::atan2(d.y, d.x) - a->heading);
  const double wheelbase = 2.47;
  const double delta = std::atan2(2.0 * wheelbase * std::sin(alpha), std::max(d.norm(), 1.0));
  Action act;
  act.steering = static_cast<float>(std::clamp(delta / (40.0 * kDegToRad), -1.0, 1.0));
  act.throttle = static_cast<float>(std::clamp(0.15 * (target_kmh - a->speed_kmh), -1.0, 1.0));
  return act;
}

void RouteFollower::act_all(const Scene& scene, std::vector<AgentAction>& out) const {
  out.clear();
  for (const AgentStep& s : scene.last().agents) {
    if (s.done) continue;
    out.push_back({s.id, act(scene, s.id)});
  }
}

}  // namespace copo::sim
