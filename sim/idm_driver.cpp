#include "sim/idm_driver.h"

#include <algorithm>
#include <cmath>

#include "sim/geometry.h"

namespace copo::sim {

std::unique_ptr<BackgroundTraffic> make_idm_traffic() { return std::make_unique<IdmDriver>(); }

IdmDriver::Memory& IdmDriver::memory(AgentId id) {
  if (id >= static_cast<int>(memory_.size())) memory_.resize(id + 1);
  return memory_[id];
}

int IdmDriver::target_lane(AgentId id) const {
  if (id < 0 || id >= static_cast<int>(memory_.size()) || !memory_[id].known) return -1;
  return memory_[id].target;
}

void IdmDriver::observe(const Scene& scene) {
  bodies_.clear();
  scene.vehicles(views_);
  for (const VehicleView& v : views_)
    bodies_.push_back({v.id, v.x, v.y, v.heading, v.obstacle ? 0.0 : v.speed_kmh, 0.5 * v.length,
                       scene.agent(v.id)});
  for (const StaticBox& b : scene.spec().static_boxes)
    bodies_.push_back({-1, b.x, b.y, b.heading, 0.0, 0.5 * b.length, nullptr});
  // A new episode restarts agent ids: forget the old ones.
  if (scene.episode_step() == 0) memory_.clear();
}

bool IdmDriver::lane_blocked(const Scene& scene, int road, int lane) const {
  const Lane& l = scene.network().road(road).lanes[lane];
  if (l.is_arc() && l.radius() < p_.min_turn_radius) return true;
  const Vec2 c = l.position(0.5 * l.length());
  for (const StaticBox& b : scene.spec().static_boxes) {
    const Obstacle box = Obstacle::box(b.x, b.y, b.heading, b.length, b.width);
    const Obstacle probe = Obstacle::box(c.x, c.y, l.heading_at(0.5 * l.length()), 0.5, 0.5);
    if (boxes_overlap(box, probe)) return true;
  }
  return false;
}

IdmDriver::Gap IdmDriver::scan(const Scene& scene, const AgentState& a, int pos, int lane,
                               bool ahead) const {
  const RoadNetwork& net = scene.network();
  const std::vector<int>& route = *a.route;
  const double my_half = 2.255;
  Gap best;
  const Lane* ln = &net.road(route[pos]).lanes[lane];
  const double s_self = ln->local({a.x, a.y}).s;
  double offset = 0.0;  // distance from the start of the first lane to the start of this one
  for (int p = pos; p < static_cast<int>(route.size()); ++p) {
    if (p > pos) {
      const Road& r = net.road(route[p]);
      lane = successor_lane(lane, static_cast<int>(r.lanes.size()));
      ln = &r.lanes[lane];
    }
    for (const Body& b : bodies_) {
      if (b.id == a.id) continue;
      const double dx = b.x - a.x, dy = b.y - a.y;
      if (dx * dx + dy * dy > (p_.lookahead + 15.0) * (p_.lookahead + 15.0)) continue;
      const LaneCoord c = ln->local({b.x, b.y});
      if (c.s < -b.half_length || c.s > ln->length() + b.half_length ||
          std::abs(c.l) > 0.5 * ln->width())
        continue;
      const double ds = offset + c.s - s_self;
      const double gap = (ahead ? ds : -ds) - my_half - b.half_length;
      if ((ahead ? ds : -ds) <= 0.0 || gap >= best.distance) continue;
      best.distance = std::max(gap, 0.01);
      best.speed_kmh = b.speed_kmh * std::cos(b.heading - a.heading);
      best.found = true;
    }
    offset += ln->length();
    if (!ahead || offset - s_self > p_.lookahead) break;
  }
  if (ahead && best.distance > p_.lookahead) best = Gap{};
  return best;
}

IdmDriver::Gap IdmDriver::yield_gap(const Scene& scene, const AgentState& a, int pos,
                                    int lane) const {
  const RoadNetwork& net = scene.network();
  const std::vector<int>& route = *a.route;
  Gap best;
  const double v_self = std::max(a.speed_kmh / 3.6, 1.0);
  double offset = 0.0, s_self = 0.0;
  for (int p = pos; p < static_cast<int>(route.size()); ++p) {
    const Road& r = net.road(route[p]);
    if (p > pos) lane = successor_lane(lane, static_cast<int>(r.lanes.size()));
    const Lane& ln = r.lanes[lane];
    if (p == pos) s_self = ln.local({a.x, a.y}).s;
    for (const LaneConflict& c : net.conflicts(route[p], lane)) {
      const double d_self = offset + c.s_self - s_self;
      if (d_self <= 0.0 || d_self > p_.lookahead) continue;
      const Road& cr = net.road(c.road);
      for (const Body& b : bodies_) {
        const AgentState* o = b.state;
        if (!o || o->id == a.id || o->road < 0) continue;
        double d_other;
        if (o->road == c.road && o->lane == c.lane) {
          d_other = c.s_other - o->coord.s;
        } else if (std::find(cr.prev.begin(), cr.prev.end(), o->road) != cr.prev.end() &&
                   successor_lane(o->lane, static_cast<int>(cr.lanes.size())) == c.lane) {
          d_other = net.road(o->road).lanes[o->lane].length() - o->coord.s + c.s_other;
        } else {
          continue;
        }
        if (d_other < -5.0) continue;  // already past the conflict
        bool yield;
        const int my_priority = net.road(route[p]).priority, its_priority = cr.priority;
        if (d_other <= 0.0) {
          yield = true;  // it is in the conflict zone now
        } else if (!o->alive()) {
          yield = d_other <= 2.0;  // an obstacle parked at the conflict
        } else if (its_priority < my_priority) {
          yield = false;  // it has to give way to us
        } else {
          const double t_other = d_other / std::max(b.speed_kmh / 3.6, 0.5);
          const double t_self = d_self / v_self;
          // Giving way to a road with priority: only go with a clear margin.
          const double margin = its_priority > my_priority ? 2.0 : 0.0;
          yield = t_other < 8.0 + margin &&
                  (t_other < t_self + margin || (t_other == t_self && o->id < a.id));
        }
        if (!yield) continue;
        const double stop = std::max(d_self - 3.0, 0.01);
        if (stop < best.distance) best = {stop, 0.0, true};
      }
    }
    offset += ln.length();
    if (offset - s_self > p_.lookahead) break;
  }
  return best;
}

Action IdmDriver::act(const Scene& scene, const AgentState& a) {
  if (!a.alive()) return {};
  const RoadNetwork& net = scene.network();
  const std::vector<int>& route = *a.route;
  const int pos = a.route_pos;
  const int road_id = route[pos];
  const Road& road = net.road(road_id);
  const int n = static_cast<int>(road.lanes.size());
  Memory& m = memory(a.id);
  if (!m.known) {
    m = Memory{};
    m.known = true;
    m.target = a.on_route ? a.lane : 0;
    m.road = road_id;
  } else if (m.road != road_id) {
    m.target = successor_lane(m.target, n);
    m.road = road_id;
  }
  m.target = std::clamp(m.target, 0, n - 1);
  const Lane& here = road.lanes[m.target];
  const LaneCoord lc = here.local({a.x, a.y});
  const double to_end = here.length() - lc.s;

  // Where the lane has to go: fewer lanes on the next road, or a lane blocked further on.
  int desired = m.target;
  bool forced = false;
  // Fewer lanes on one of the next two roads (a merge ahead): move over in good time.
  for (int q = pos + 1; q <= pos + 2 && q < static_cast<int>(route.size()); ++q) {
    const int lanes = static_cast<int>(net.road(route[q]).lanes.size());
    if (m.target >= lanes) {
      desired = std::min(desired, lanes - 1);
      forced = true;
    }
  }
  double ahead_len = to_end;
  for (int q = pos; q < static_cast<int>(route.size()) && q <= pos + 3 && !forced; ++q) {
    const Road& r = net.road(route[q]);
    if (q > pos && ahead_len > 60.0) break;
    if (q > pos) ahead_len += r.lanes[0].length();
    if (m.target >= static_cast<int>(r.lanes.size())) continue;
    if (!lane_blocked(scene, route[q], m.target)) continue;
    // The nearest open lane of the blocked road that exists here too.
    for (int d = 1; d < n && !forced; ++d) {
      for (int cand : {m.target - d, m.target + d}) {
        if (cand < 0 || cand >= n || cand >= static_cast<int>(r.lanes.size())) continue;
        if (!lane_blocked(scene, route[q], cand)) {
          desired = cand;
          forced = true;
          break;
        }
      }
    }
  }
  bool creep = false;
  ++m.steps_in_lane;
  const Gap front = scan(scene, a, pos, m.target, true);
  // One lane at a time: a new change starts once the previous one is complete.
  const bool settled =
      std::abs(lc.l) < 0.75 &&
      std::abs(wrap_angle(here.heading_at(std::clamp(lc.s, 0.0, here.length())) - a.heading)) <
          0.15;
  if (desired != m.target && !settled) {
    creep = forced;
  } else if (desired != m.target) {
    const int cand = m.target + (desired > m.target ? 1 : -1);
    const Gap f = scan(scene, a, pos, cand, true), b = scan(scene, a, pos, cand, false);
    if (f.distance >= p_.front_gap && b.distance >= p_.back_gap) {
      m.target = cand;
      m.steps_in_lane = 0;
    } else {
      creep = true;
    }
  } else if (p_.overtake && !forced && settled && !here.is_arc() &&
             m.steps_in_lane > p_.overtake_after_steps && front.found) {
    for (int cand : {m.target - 1, m.target + 1}) {
      if (cand < 0 || cand >= n) continue;
      const Gap f = scan(scene, a, pos, cand, true), b = scan(scene, a, pos, cand, false);
      const double lane_speed = f.found ? f.speed_kmh : p_.target_kmh;
      if (lane_speed > front.speed_kmh + p_.overtake_speed_gain_kmh && f.distance >= p_.front_gap &&
          b.distance >= p_.back_gap) {
        m.target = cand;
        m.steps_in_lane = 0;
        break;
      }
    }
  }

  // Longitudinal: IDM towards the desired speed, behind the leader of the lanes we occupy.
  double v0 = creep ? p_.creep_kmh : p_.target_kmh;
  for (int q = pos; q <= std::min<int>(pos + 1, static_cast<int>(route.size()) - 1); ++q) {
    const Road& r = net.road(route[q]);
    const Lane& ln = r.lanes[successor_lane(m.target, static_cast<int>(r.lanes.size()))];
    if (q > pos && to_end > 20.0) break;
    if (ln.is_arc()) v0 = std::min(v0, 3.6 * std::sqrt(p_.max_lateral_acc * ln.radius()));
    if (q > pos && scene.rules().slow_approach(r)) v0 = std::min(v0, p_.creep_kmh);
  }
  Gap lead = front;
  if (a.on_route && a.lane != m.target && a.lane >= 0 && a.lane < n) {
    const Gap other = scan(scene, a, pos, a.lane, true);
    if (other.distance < lead.distance) lead = other;
  }
  const Gap yield = yield_gap(scene, a, pos, m.target);
  if (yield.distance < lead.distance) lead = yield;
  // A lane change that has to happen before this road ends waits for its gap at the end.
  if (forced && desired != m.target && to_end < lead.distance + 2.0)
    lead = {std::max(to_end - 2.0, 0.01), 0.0, true};
  const double v = a.speed_kmh;
  double acc = p_.acc * (1.0 - std::pow(std::max(v, 0.0) / std::max(v0, 1e-3), p_.delta));
  if (lead.found) {
    // Speeds in km/h against distances in metres, as in the reference driver: a generous gap
    // (m/s here packed the junctions and jammed them).
    const double dv = v - lead.speed_kmh;
    const double d_star = p_.d0 + v * p_.time_headway + v * dv / (2.0 * std::sqrt(p_.acc * p_.dec));
    acc -= p_.acc * (d_star / lead.distance) * (d_star / lead.distance);
  }
  double throttle = std::clamp(acc, -1.0, 1.0);
  // Where negative throttle reverses (Parking Lot) it only brakes while rolling forwards.
  if (scene.spec().allow_reverse && throttle < 0.0) {
    const double forward =
        (a.x - a.last_x) * std::cos(a.heading) + (a.y - a.last_y) * std::sin(a.heading);
    if (forward < 0.02) throttle = 0.0;
  }
  // The scene's rules may hold the vehicle (Tollgate: in the gate until the wait is over).
  if (scene.rules().holds(a)) throttle = -1.0;

  // Lateral: PID on the heading error to the lane 1 m ahead plus PID on the lateral offset.
  const Lane& target = road.lanes[m.target];
  const LaneCoord tc = target.local({a.x, a.y});
  double lane_heading;
  if (tc.s + 1.0 <= target.length() || pos + 1 >= static_cast<int>(route.size())) {
    lane_heading = target.heading_at(std::min(tc.s + 1.0, target.length()));
  } else {
    const Road& nr = net.road(route[pos + 1]);
    const Lane& nl = nr.lanes[successor_lane(m.target, static_cast<int>(nr.lanes.size()))];
    lane_heading = nl.heading_at(std::min(tc.s + 1.0 - target.length(), nl.length()));
  }
  const double he = wrap_angle(lane_heading - a.heading);
  const double le = -tc.l;
  m.heading_integral += he;
  m.lateral_integral += le;
  const double steer = p_.heading_kp * he + p_.heading_ki * m.heading_integral +
                       p_.heading_kd * (he - m.heading_prev) + p_.lateral_kp * le +
                       p_.lateral_ki * m.lateral_integral + p_.lateral_kd * (le - m.lateral_prev);
  m.heading_prev = he;
  m.lateral_prev = le;
  return {static_cast<float>(std::clamp(steer, -1.0, 1.0)), static_cast<float>(throttle)};
}

void IdmDriver::act_all(const Scene& scene, std::vector<AgentAction>& out) {
  observe(scene);
  out.clear();
  for (const AgentStep& s : scene.last().agents) {
    if (s.done) continue;
    const AgentState* a = scene.agent(s.id);
    if (a) out.push_back({s.id, act(scene, *a)});
  }
}

}  // namespace copo::sim
