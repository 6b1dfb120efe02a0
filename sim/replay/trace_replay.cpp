#include "sim/replay/trace_replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "sim/replay/metadrive_frame.h"
#include "sim/scene.h"
#include "sim/vehicle_control.h"

namespace copo::sim::replay {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double heading_err_deg(double a, double b) { return std::abs(wrap_angle(a - b)) / kDegToRad; }

// The columns of each observation block of a scene (sim.md section 3's order).
std::vector<BlockError> blocks_of(const ObservationLayout& l, int lidar_rays) {
  std::vector<BlockError> b;
  int at = 0;
  auto add = [&](const char* name, int n) {
    if (n > 0) b.push_back({name, at, at + n, 0.0, -1});
    at += n;
  };
  if (l.side_rays > 0 || l.lane_line_rays > 0) {
    add("side_detector", l.side_rays);
    if (l.side_rays == 0) add("ego", 2);
    add("ego", 6);
    add("lane_line_detector", l.lane_line_rays);
    if (l.lane_line_rays == 0) add("ego", 1);
  } else {
    add("ego", 9);
  }
  if (l.navigation) add("navigation", 10);
  add("lidar", lidar_rays);
  add("rules", l.rule_values);
  return b;
}

std::string metadrive_reasons(const TraceRow& r) {
  std::string s;
  auto add = [&](bool on, const char* name) {
    if (!on) return;
    if (!s.empty()) s += "+";
    s += name;
  };
  add(r.arrive_dest, "success");
  add(r.crash_vehicle || r.crash_object || r.crash_building, "crash");
  add(r.out_of_road, "out_of_road");
  add(r.max_step, "max_step");
  return s.empty() ? "done" : s;
}

bool reason_matches(const std::string& reasons, const std::string& ours) {
  size_t start = 0;
  for (;;) {
    const size_t plus = reasons.find('+', start);
    if (reasons.substr(start, plus == std::string::npos ? std::string::npos : plus - start) == ours)
      return true;
    if (plus == std::string::npos) return false;
    start = plus + 1;
  }
}

// Where a MetaDrive pose lies on our network, as a hand placement (nullopt: on no lane).
std::optional<ManualSpawn> placement(const RoadNetwork& net, const TraceRow& r) {
  const Pose2 p = from_metadrive(r.x, r.y, r.heading);
  // Of the lanes under the pose, the one its heading follows (a parking space's way in and way
  // out are the same strip in opposite directions), then the nearest centre.
  int best_road = -1, best_lane = -1;
  LaneCoord best_coord;
  double best_key = std::numeric_limits<double>::infinity();
  for (const Road& road : net.roads()) {
    for (size_t k = 0; k < road.lanes.size(); ++k) {
      const Lane& lane = road.lanes[k];
      const LaneCoord c = lane.local({p.x, p.y});
      if (!lane.contains(c)) continue;
      const double dh =
          std::abs(wrap_angle(p.heading - lane.heading_at(std::clamp(c.s, 0.0, lane.length()))));
      const double key = (dh > 0.5 * kPi ? 100.0 : 0.0) + std::abs(c.l);
      if (key < best_key)
        best_key = key, best_road = road.id, best_lane = static_cast<int>(k), best_coord = c;
    }
  }
  if (best_road < 0) return std::nullopt;
  const Lane& lane = net.road(best_road).lanes[best_lane];
  ManualSpawn m;
  m.road = best_road;
  m.lane = best_lane;
  m.s = best_coord.s;
  m.l = best_coord.l;
  m.heading_offset = wrap_angle(p.heading - lane.heading_at(std::clamp(m.s, 0.0, lane.length())));
  m.speed = r.speed_kmh / 3.6;
  m.engine_force = r.max_engine_force;
  m.brake_force = r.max_brake_force;
  return m;
}

// The trace does not record destinations: take the reachable one whose navigation values
// (the next checkpoints) best match the agent's first observation in MetaDrive. Routes that
// share their first checkpoints tie there (every exit of the Roundabout), so where the agent's
// last pose in the trace lies on one of our roads past its spawn road (`later_road`), only
// destinations whose route passes that road are candidates.
// `taken`: destinations that only one agent may hold (a parking space) and an agent placed
// before holds.
int infer_destination(Scene& probe, const ManualSpawn& m, const TraceRow& r,
                      const BlockError* navigation, const std::set<int>& taken, int later_road) {
  const RoadNetwork& net = probe.network();
  const auto& candidates = net.reachable_destinations(m.road);
  if (!navigation || r.obs.empty() || candidates.empty()) return -1;
  auto passes = [&](int d) {
    const std::vector<int>& route = net.route(m.road, d);
    return std::find(route.begin(), route.end(), later_road) != route.end();
  };
  const bool by_route = later_road >= 0 && later_road != m.road &&
                        std::any_of(candidates.begin(), candidates.end(), passes);
  int best = -1;
  double best_err = std::numeric_limits<double>::infinity();
  for (int d : candidates) {
    if (taken.count(d) || (by_route && !passes(d))) continue;
    ManualSpawn c = m;
    c.destination = d;
    try {
      const StepResult& res = probe.reset(0, std::span<const ManualSpawn>(&c, 1));
      double err = 0;
      for (int k = navigation->begin; k < navigation->end; ++k)
        err += std::abs(res.agents[0].obs[k] - r.obs[k]);
      if (err < best_err) best_err = err, best = d;
    } catch (const std::invalid_argument&) {
      // Not a destination the scene's rules allow from here.
    }
  }
  return best;
}

struct OurEnd {
  int step = -1;
  std::string reason;
};

SceneConfig replay_config(const Trace& trace, const ReplayOptions& o) {
  SceneConfig c;
  c.scene = o.scene;
  c.respawn = false;  // MetaDrive's respawns are placed from the trace instead
  c.delay_done = o.delay_done;
  c.metadrive_ego_obs = true;
  c.num_agents = std::max(1, static_cast<int>(trace.by_step[0].size()));
  for (const std::string& kv : o.overrides) apply_scene_override(c, kv);
  return c;
}

ReplayReport replay_dynamics(const Trace& trace, const ReplayOptions& o, ReplayReport rep) {
  const TraceRow& first = trace.rows[trace.by_step[0][0]];
  const SceneConfig c = replay_config(trace, o);
  VehicleParams params;
  params.allow_reverse = scene_spec(o.scene).allow_reverse;
  if (c.spawn_at_rest) params.spawn_height = -1.0;
  PhysicsWorld world(params);
  const Pose2 p0 = from_metadrive(first.x, first.y, first.heading);
  const int v = world.add_vehicle(p0.x, p0.y, p0.heading, first.speed_kmh / 3.6);
  double speed_kmh = first.speed_kmh;
  for (int t = 1; t <= trace.last_step && t < static_cast<int>(trace.by_step.size()); ++t) {
    if (trace.by_step[t].empty()) break;
    const TraceRow& r = trace.rows[trace.by_step[t][0]];
    const Action a = clipped({r.act_steering, r.act_throttle});
    // The trace's drawn forces when it records them, else MetaDrive's static vehicle's.
    const bool drawn = !c.uniform_vehicles && first.max_engine_force > 0;
    const double engine = drawn ? first.max_engine_force : params.engine_force;
    const double brake = drawn ? first.max_brake_force : params.brake_force;
    world.set_control(v, control_for(a, speed_kmh, params, engine, brake));
    // MetaDrive reports the pose its motion state holds, which Bullet's latency interpolation
    // leaves one substep behind the body: compare with our pose after the fourth substep. Its
    // speed is the body's own (after the fifth).
    for (int k = 0; k < 4; ++k) world.substep(0.02);
    const VehicleState s = world.state(v);
    world.substep(0.02);
    speed_kmh = world.state(v).speed * 3.6;
    const Pose2 md = from_metadrive(r.x, r.y, r.heading);
    const double pos = std::hypot(s.x - md.x, s.y - md.y);
    rep.per_step.push_back(
        {t, md.x, md.y, md.heading, r.speed_kmh, s.x, s.y, s.heading, speed_kmh});
    if (t == 10) rep.pos_err_10 = pos;
    if (t == 50) rep.pos_err_50 = pos;
    if (t == 200) rep.pos_err_200 = pos;
    if (t <= 50) {
      rep.heading_err_deg_max =
          std::max(rep.heading_err_deg_max, heading_err_deg(s.heading, md.heading));
      rep.speed_err_kmh_max = std::max(rep.speed_err_kmh_max, std::abs(speed_kmh - r.speed_kmh));
    }
    rep.steps = t;
  }
  return rep;
}

}  // namespace

ReplayReport replay_trace(const Trace& trace, const ReplayOptions& o) {
  ReplayReport rep;
  rep.scene = o.scene;
  std::map<std::string, int> first_step;
  for (const TraceRow& r : trace.rows) first_step.emplace(r.agent, r.step);
  rep.agents = static_cast<int>(first_step.size());
  rep.kind = rep.agents == 1 ? "dynamics" : "multiagent";
  if (rep.kind == "dynamics") return replay_dynamics(trace, o, rep);

  const SceneConfig c = replay_config(trace, o);
  Scene scene(c);
  SceneConfig probe_config = c;
  probe_config.num_agents = 1;
  Scene probe(probe_config);
  rep.obs_blocks = blocks_of(scene.spec().observation, scene.config().lidar_rays);
  const BlockError* navigation = nullptr;
  for (const BlockError& b : rep.obs_blocks)
    if (b.name == "navigation") navigation = &b;

  // Each agent's last trustworthy row: its last, or the one before its ending (MetaDrive has
  // already recycled a vehicle that arrived, so the ending row's pose may be another's).
  std::map<std::string, const TraceRow*> last_row;
  for (const TraceRow& r : trace.rows) {
    auto it = last_row.find(r.agent);
    if (it != last_row.end() && it->second->done) continue;
    if (r.done && it != last_row.end()) continue;
    last_row[r.agent] = &r;
  }
  // A trace row's agent as a placement of ours (nullopt, counted, when on none of our lanes).
  std::set<int> taken;  // the parking spaces the initial agents head for, one agent each
  auto spawn_for = [&](const TraceRow& r) {
    auto m = placement(scene.network(), r);
    if (!m) {
      ++rep.unplaced;
      return m;
    }
    const auto later = placement(scene.network(), *last_row.at(r.agent));
    m->destination = infer_destination(probe, *m, r, navigation, taken, later ? later->road : -1);
    if (c.uniform_vehicles) m->engine_force = m->brake_force = 0;  // the scene's fixed forces
    return m;
  };
  // Step 0: the initial agents, in trace order.
  std::map<std::string, AgentId> id_of;
  std::vector<ManualSpawn> spawns;
  std::vector<const TraceRow*> placed_rows;
  for (int i : trace.by_step[0]) {
    const TraceRow& r = trace.rows[i];
    auto m = spawn_for(r);
    if (!m) continue;
    if (m->destination >= 0 && scene.network().road(m->destination).zone_entry)
      taken.insert(m->destination);
    spawns.push_back(*m);
    placed_rows.push_back(&r);
  }
  taken.clear();  // respawns: the scene's own rules refuse a space held (counted as unplaced)
  const StepResult& r0 = scene.reset(0, spawns);
  for (size_t k = 0; k < placed_rows.size(); ++k) {
    id_of[placed_rows[k]->agent] = r0.agents[k].id;
    const TraceRow& r = *placed_rows[k];
    if (static_cast<int>(r.obs.size()) != r0.obs_dim)
      throw std::runtime_error("trace observations have " + std::to_string(r.obs.size()) +
                               " values, scene " + o.scene + " has " + std::to_string(r0.obs_dim) +
                               ": is it a trace of this scene?");
    rep.obs0.push_back(
        {r.agent, r.obs, std::vector<float>(r0.agents[k].obs, r0.agents[k].obs + r0.obs_dim)});
    for (BlockError& b : rep.obs_blocks) {
      for (int j = b.begin; j < b.end; ++j) {
        const double e = std::abs(r0.agents[k].obs[j] - r.obs[j]);
        if (e > b.max_err) b.max_err = e, b.worst_index = j;
        rep.obs_err_max = std::max(rep.obs_err_max, e);
      }
    }
  }

  std::map<std::string, int> md_end_step;
  std::map<std::string, std::string> md_end_reason;
  struct OurPlace {
    std::string road, destination;
    double s = -1;
  };
  std::map<std::string, OurPlace> ours_at_md_end;
  std::map<AgentId, OurEnd> our_end;
  std::vector<AgentAction> actions;
  for (int t = 1; t <= trace.last_step; ++t) {
    actions.clear();
    for (int i : trace.by_step[t]) {
      const TraceRow& r = trace.rows[i];
      auto it = id_of.find(r.agent);
      if (r.has_action && it != id_of.end() && !our_end.count(it->second))
        actions.push_back({it->second, {r.act_steering, r.act_throttle}});
    }
    const StepResult& res = scene.step(actions);
    for (const AgentStep& s : res.agents)
      if (s.done && !our_end.count(s.id)) our_end[s.id] = {t, termination_name(s.info.termination)};
    std::vector<double> pos;
    for (int i : trace.by_step[t]) {
      const TraceRow& r = trace.rows[i];
      if (r.done && !md_end_step.count(r.agent)) {
        md_end_step[r.agent] = t;
        md_end_reason[r.agent] = metadrive_reasons(r);
        auto id = id_of.find(r.agent);
        if (const AgentState* a = id == id_of.end() ? nullptr : scene.agent(id->second)) {
          const RoadNetwork& net = scene.network();
          ours_at_md_end[r.agent] = {a->road >= 0 ? net.road(a->road).name : "",
                                     a->destination >= 0 ? net.road(a->destination).name : "",
                                     a->road >= 0 ? a->coord.s : -1};
        }
      }
      auto it = id_of.find(r.agent);
      if (!r.has_action || it == id_of.end()) continue;
      auto ended = our_end.find(it->second);
      if (ended != our_end.end() && ended->second.step < t) continue;
      const AgentState* a = scene.agent(it->second);
      if (!a) continue;
      const Pose2 md = from_metadrive(r.x, r.y, r.heading);
      // MetaDrive's pose lags one substep behind its body (replay_dynamics): ours taken back
      // by one substep along the heading.
      const double back = a->speed_kmh / 3.6 * scene.config().physics_dt;
      pos.push_back(std::hypot(a->x - back * std::cos(a->heading) - md.x,
                               a->y - back * std::sin(a->heading) - md.y));
      if (static_cast<int>(r.obs.size()) == res.obs_dim && pos.back() < 0.05 &&
          heading_err_deg(a->heading, md.heading) < 0.5) {
        for (const AgentStep& st : res.agents) {
          if (st.id != a->id) continue;
          if (rep.obs_blocks_later.empty()) {
            rep.obs_blocks_later = rep.obs_blocks;
            for (BlockError& b : rep.obs_blocks_later) b.max_err = 0, b.worst_index = -1;
          }
          for (BlockError& b : rep.obs_blocks_later)
            for (int j = b.begin; j < b.end; ++j) {
              const double e = std::abs(st.obs[j] - r.obs[j]);
              if (e > b.max_err) b.max_err = e, b.worst_index = j;
              b.sum_err += e;
              ++b.values;
              b.over += e > 0.01;
            }
          ++rep.obs_later_samples;
          rep.obs0.push_back({r.agent + "@" + std::to_string(t),
                              std::vector<float>(r.obs.begin(), r.obs.end()),
                              std::vector<float>(st.obs, st.obs + res.obs_dim)});
        }
      }
      if (t <= 50) {
        rep.heading_err_deg_max =
            std::max(rep.heading_err_deg_max, heading_err_deg(a->heading, md.heading));
        rep.speed_err_kmh_max =
            std::max(rep.speed_err_kmh_max, std::abs(a->speed_kmh - r.speed_kmh));
      }
    }
    if (!pos.empty()) {
      if (t == 10) rep.pos_err_10 = median(pos);
      if (t == 50) rep.pos_err_50 = median(pos);
      if (t == 200) rep.pos_err_200 = median(pos);
    }
    // MetaDrive's respawns of this step: an agent's first row, before its first action.
    for (int i : trace.by_step[t]) {
      const TraceRow& r = trace.rows[i];
      if (first_step[r.agent] != t) continue;
      auto m = spawn_for(r);
      if (!m) continue;
      try {
        id_of[r.agent] = scene.place(*m);
      } catch (const std::invalid_argument&) {
        ++rep.unplaced;  // no destination free for it here (Parking Lot)
      }
    }
    rep.steps = t;
    if (res.episode_done) break;
  }

  // Endings: every agent that appeared within the window.
  int agree = 0, considered = 0;
  for (const auto& [agent, step] : first_step) {
    if (step > o.done_window) continue;
    auto id = id_of.find(agent);
    if (id == id_of.end()) continue;
    EndingComparison e;
    e.agent = agent;
    auto md = md_end_step.find(agent);
    if (md != md_end_step.end())
      e.metadrive_step = md->second, e.metadrive_reasons = md_end_reason[agent];
    if (auto at = ours_at_md_end.find(agent); at != ours_at_md_end.end()) {
      e.ours_road_at_md_end = at->second.road;
      e.ours_destination = at->second.destination;
      e.ours_s_at_md_end = at->second.s;
    }
    auto ours = our_end.find(id->second);
    if (ours != our_end.end()) e.ours_step = ours->second.step, e.ours_reason = ours->second.reason;
    const bool md_in = e.metadrive_step >= 0 && e.metadrive_step <= o.done_window;
    const bool ours_in = e.ours_step >= 0 && e.ours_step <= o.done_window;
    if (!md_in && !ours_in) {
      e.agree = true;
    } else {
      e.agree = e.metadrive_step >= 0 && e.ours_step >= 0 &&
                std::abs(e.metadrive_step - e.ours_step) <= o.done_tolerance &&
                reason_matches(e.metadrive_reasons, e.ours_reason);
    }
    agree += e.agree;
    ++considered;
    rep.endings.push_back(e);
  }
  rep.done_agreement = considered ? static_cast<double>(agree) / considered : 1.0;
  return rep;
}

std::string to_json(const ReplayReport& r, bool with_endings) {
  std::string s = "{";
  char buf[512];
  auto num = [&](const char* key, std::optional<double> v) {
    if (v && std::isfinite(*v))
      std::snprintf(buf, sizeof buf, "\"%s\": %.6g, ", key, *v);
    else
      std::snprintf(buf, sizeof buf, "\"%s\": null, ", key);
    s += buf;
  };
  s += "\"kind\": \"" + r.kind + "\", \"scene\": \"" + r.scene + "\", ";
  s += "\"steps\": " + std::to_string(r.steps) + ", \"agents\": " + std::to_string(r.agents) +
       ", \"unplaced\": " + std::to_string(r.unplaced) + ", ";
  s += "\"pos_err_m\": {";
  std::snprintf(buf, sizeof buf, "\"10\": %s, \"50\": %s, \"200\": %s}, ",
                r.pos_err_10 ? std::to_string(*r.pos_err_10).c_str() : "null",
                r.pos_err_50 ? std::to_string(*r.pos_err_50).c_str() : "null",
                r.pos_err_200 ? std::to_string(*r.pos_err_200).c_str() : "null");
  s += buf;
  num("heading_err_deg_max", r.heading_err_deg_max);
  num("speed_err_kmh_max", r.speed_err_kmh_max);
  if (r.kind == "multiagent") {
    num("obs_err_max", r.obs_err_max);
    s += "\"obs_err_max_by_block\": {";
    std::map<std::string, double> by_name;
    for (const BlockError& b : r.obs_blocks) by_name[b.name] = std::max(by_name[b.name], b.max_err);
    bool first = true;
    for (const auto& [name, err] : by_name) {
      std::snprintf(buf, sizeof buf, "%s\"%s\": %.6g", first ? "" : ", ", name.c_str(), err);
      s += buf;
      first = false;
    }
    s += "}, ";
    if (r.obs_later_samples > 0) {
      s += "\"obs_err_later_by_block\": {";
      // Per block: the largest error, its column, and the mean error.
      std::map<std::string, BlockError> later;
      for (const BlockError& b : r.obs_blocks_later) {
        BlockError& m = later[b.name];
        if (b.max_err >= m.max_err) m.max_err = b.max_err, m.worst_index = b.worst_index;
        m.sum_err += b.sum_err;
        m.values += b.values;
        m.over += b.over;
      }
      bool first_later = true;
      for (const auto& [name, e] : later) {
        std::snprintf(buf, sizeof buf, "%s\"%s\": [%.6g, %d, %.6g, %.6g]", first_later ? "" : ", ",
                      name.c_str(), e.max_err, e.worst_index,
                      e.values > 0 ? e.sum_err / e.values : 0.0,
                      e.values > 0 ? double(e.over) / e.values : 0.0);
        s += buf;
        first_later = false;
      }
      s += "}, ";
      num("obs_later_samples", r.obs_later_samples);
    }
    num("done_agreement", r.done_agreement);
    if (with_endings) {
      s += "\"endings\": [";
      for (size_t k = 0; k < r.endings.size(); ++k) {
        const EndingComparison& e = r.endings[k];
        std::snprintf(buf, sizeof buf,
                      "%s{\"agent\": \"%s\", \"metadrive\": [%d, \"%s\"], \"ours\": [%d, \"%s\"], "
                      "\"agree\": %s, \"ours_at_metadrive_end\": {\"road\": \"%s\", \"s\": %.2f, "
                      "\"destination\": \"%s\"}}",
                      k ? ", " : "", e.agent.c_str(), e.metadrive_step, e.metadrive_reasons.c_str(),
                      e.ours_step, e.ours_reason.c_str(), e.agree ? "true" : "false",
                      e.ours_road_at_md_end.c_str(), e.ours_s_at_md_end,
                      e.ours_destination.c_str());
        s += buf;
      }
      s += "], ";
    }
  }
  s.resize(s.size() - 2);
  s += "}";
  return s;
}

}  // namespace copo::sim::replay
