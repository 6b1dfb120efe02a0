#include "sim/scene.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/geometry.h"
#include "sim/radius_query.h"
#include "sim/vehicle_control.h"

namespace copo::sim {

const char* termination_name(Termination t) {
  switch (t) {
    case Termination::kNone:
      return "none";
    case Termination::kSuccess:
      return "success";
    case Termination::kCrash:
      return "crash";
    case Termination::kOutOfRoad:
      return "out_of_road";
    case Termination::kMaxStep:
      return "max_step";
  }
  return "unknown";
}

const char* out_of_road_cause_name(OutOfRoadCause c) {
  switch (c) {
    case OutOfRoadCause::kNone:
      return "none";
    case OutOfRoadCause::kOffLanes:
      return "off_lanes";
    case OutOfRoadCause::kYellowLine:
      return "yellow_line";
    case OutOfRoadCause::kWhiteLine:
      return "white_line";
    case OutOfRoadCause::kSceneRule:
      return "scene_rule";
    case OutOfRoadCause::kSidewalk:
      return "sidewalk";
  }
  return "unknown";
}

namespace {
std::atomic<long> scenes_constructed{0};
}  // namespace

long Scene::constructed() { return scenes_constructed.load(); }

Scene::Scene(const SceneConfig& config, std::unique_ptr<BackgroundTraffic> traffic)
    : config_(resolve_scene_config(config)),
      spec_(scene_spec(config_.scene, config_.road_network_version)),
      network_(spec_.network),
      lidar_(config_.lidar_rays, config_.lidar_range),
      rng_(config_.seed),
      respawn_one_random_(config_.respawn_rule == "one_random"),
      rules_(spec_.make_rules ? spec_.make_rules(config_) : std::make_unique<SceneRules>()),
      traffic_(std::move(traffic)) {
  scenes_constructed.fetch_add(1);
  obs_dim_ = spec_.observation.dim(config_.lidar_rays);
  // Road network version 2 comes with MetaDrive's line bodies (sim/line_detector.h).
  const bool line_bodies = config_.road_network_version >= 2;
  // Version 2 ends agents by the scene's MetaDrive rule, sidewalks included; version 1 as before.
  out_of_road_ = line_bodies
                     ? spec_.metadrive_out_of_road
                     : SceneSpec::OutOfRoad{true, spec_.white_line_out_of_road, true, false};
  if (line_bodies && config_.road_network_version < out_of_road_.yellow_line_from_version)
    out_of_road_.yellow_line = false;
  if (out_of_road_.sidewalk) sidewalks_ = std::make_unique<Sidewalks>(*network_);
  if (spec_.observation.side_rays > 0)
    side_detector_ = std::make_unique<LineDetector>(*network_, true, line_bodies);
  if (spec_.observation.lane_line_rays > 0)
    lane_line_detector_ = std::make_unique<LineDetector>(*network_, false, line_bodies);
  for (const StaticBox& b : spec_.static_boxes)
    static_obstacles_.push_back(Obstacle::box(b.x, b.y, b.heading, b.length, b.width));
  for (const Road& r : network_->roads()) {
    const Lane& lane0 = r.lanes[0];
    const double n = static_cast<double>(r.lanes.size());
    road_checkpoint_.push_back(lane0.position(lane0.length(), -(0.5 * n - 0.5) * lane0.width()));
    road_end_.push_back(lane0.position(lane0.length(), 0.0));
    road_end_across_.push_back(lane0.position(lane0.length(), -lane0.width()) - road_end_.back());
  }
  const size_t capacity = 4 * static_cast<size_t>(network_->spawn_capacity()) + 16;
  agents_.reserve(capacity);
  obstacles_.reserve(capacity);
  obstacle_of_agent_.reserve(capacity);
  result_agent_index_.reserve(capacity);
  result_.agents.reserve(capacity);
  obs_buffer_.resize(capacity * obs_dim_);
  id_to_index_.reserve(4096);
  result_.obs_dim = obs_dim_;
}

Scene::~Scene() = default;

void Scene::clear_world() {
  agents_.clear();
  id_to_index_.clear();
  // A fresh Bullet world per episode: no solver caches or pair orderings survive a reset, so an
  // episode depends only on its seed and actions.
  physics_.reset();
  VehicleParams params;
  params.allow_reverse = spec_.allow_reverse;
  if (config_.spawn_at_rest) params.spawn_height = -1.0;
  physics_ = std::make_unique<PhysicsWorld>(params);
  rules_->reset(*network_);
  for (const StaticBox& b : spec_.static_boxes)
    physics_->add_static_box(b.x, b.y, b.heading, b.length, b.width, b.height);
  episode_step_ = 0;
  next_id_ = 0;
  respawns_by_road_.assign(network_->num_roads(), 0);
  result_.episode_done = false;
  counts_[0] = counts_[1] = PopulationCounts{};
}

const StepResult& Scene::reset(uint64_t seed) { return reset(seed, {}); }

const StepResult& Scene::reset(uint64_t seed, std::span<const ManualSpawn> spawns) {
  clear_world();
  rng_.reseed(seed);
  result_agent_index_.clear();
  if (spawns.empty()) {
    const auto slots = network_->spawn_slots(config_.spawn_slots_from_road_start);
    std::vector<int> order(slots.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    for (int k = 0; k < config_.num_agents; ++k) {
      const int j = k + static_cast<int>(rng_.uniform_int(order.size() - k));
      std::swap(order[k], order[j]);
    }
    // The rules may want some slots filled first (Parking Lot: agents in spaces, so that
    // entrance agents choose among the spaces that are still free).
    std::stable_partition(order.begin(), order.begin() + config_.num_agents,
                          [&](int i) { return rules_->spawns_first(*network_, slots[i]); });
    for (int k = 0; k < config_.num_agents; ++k) {
      const SpawnSlot& slot = slots[order[k]];
      const double ds = rng_.uniform(-1.0, 1.0);
      const double dl = rng_.uniform(-0.25, 0.25);
      if (!spawn(slot.road, slot.lane, slot.s + ds, dl, 0.0, 0.0, -1))
        throw std::logic_error("reset: no destination for an agent on road " +
                               network_->road(slot.road).name);
    }
  } else {
    for (const ManualSpawn& m : spawns) spawn_manual(m);
  }
  for (size_t i = 0; i < agents_.size(); ++i)
    if (!agents_[i].rule_based) result_agent_index_.push_back(static_cast<int>(i));
  finish_result();
  return result_;
}

AgentState& Scene::spawn_manual(const ManualSpawn& m) {
  if (m.road < 0 || m.road >= network_->num_roads())
    throw std::invalid_argument("ManualSpawn.road " + std::to_string(m.road) + " does not exist");
  if (m.lane < 0 || m.lane >= static_cast<int>(network_->road(m.road).lanes.size()))
    throw std::invalid_argument("ManualSpawn.lane " + std::to_string(m.lane) + " does not exist");
  AgentState* a = spawn(m.road, m.lane, m.s, m.l, m.heading_offset, m.speed, m.destination,
                        m.engine_force, m.brake_force);
  if (!a)
    throw std::invalid_argument("ManualSpawn on road " + network_->road(m.road).name +
                                ": no free destination");
  return *a;
}

AgentId Scene::place(const ManualSpawn& m) {
  if (!physics_) throw std::logic_error("Scene::place before reset()");
  const AgentState& a = spawn_manual(m);
  // Seen by the other agents' sensors from now on, as a respawn is.
  build_obstacles();
  return a.id;
}

int Scene::choose_destination(int road) {
  rules_->destinations(*network_, road, candidates_);
  if (candidates_.empty()) return -1;
  return candidates_[rng_.uniform_int(candidates_.size())];
}

AgentState* Scene::spawn(int road, int lane, double s, double l, double heading_offset,
                         double speed, int destination, double engine_force, double brake_force) {
  const RoadNetwork& net = *network_;
  const Lane& ln = net.road(road).lanes[lane];
  const Vec2 p = ln.position(s, l);
  const double h = ln.heading_at(s) + heading_offset;
  if (destination < 0) destination = choose_destination(road);
  if (destination < 0) return nullptr;
  rules_->on_destination(net, destination, next_id_);
  const std::vector<int>& route = net.route(road, destination);
  if (route.empty())
    throw std::invalid_argument("no route from road " + net.road(road).name + " to road " +
                                net.road(destination).name);
  AgentState a;
  a.id = next_id_++;
  a.vehicle = physics_->add_vehicle(p.x, p.y, h, speed);
  a.z = physics_->state(a.vehicle).z;
  a.route = &route;
  a.road = road;
  a.lane = lane;
  a.coord = {s, l};
  a.x = a.last_x = p.x;
  a.y = a.last_y = p.y;
  a.heading = a.last_heading = a.lagged_heading = a.last_lagged_heading = h;
  a.speed_kmh = speed * 3.6;
  a.spawned_now = true;
  for (int r : route) a.route_length += net.road(r).lanes[0].length();
  a.destination = destination;
  const VehicleParams& vp = physics_->params();
  if (engine_force > 0 && brake_force > 0) {
    a.engine_force = engine_force;
    a.brake_force = brake_force;
  } else if (config_.uniform_vehicles) {
    a.engine_force = vp.engine_force;
    a.brake_force = vp.brake_force;
  } else {
    const double u = rng_.uniform();
    a.engine_force = vp.engine_force_min + vp.force_spread * u;
    a.brake_force = vp.brake_force_min + vp.force_spread * u;
  }
  // Mixed populations: this fraction of new vehicles is driven by the rule-based driver.
  if (config_.idm_fraction > 0.0) a.rule_based = rng_.uniform() < config_.idm_fraction;
  ++counts_[a.rule_based].spawned;
  agents_.push_back(a);
  id_to_index_.push_back(static_cast<int>(agents_.size()) - 1);
  return &agents_.back();
}

void Scene::apply_actions(std::span<const AgentAction> actions) {
  pending_.assign(agents_.size(), Action{});
  for (const AgentAction& aa : actions) {
    if (aa.id < 0 || aa.id >= next_id_)
      throw std::invalid_argument("action for agent id " + std::to_string(aa.id) +
                                  ", which was never spawned in this episode");
    const int idx = id_to_index_[aa.id];
    if (idx < 0 || !agents_[idx].alive()) continue;
    pending_[idx] = aa.action;
  }
  // Rule-based vehicles take their own actions; actions sent for them are ignored.
  bool any_rule_based = false;
  for (const AgentState& a : agents_) any_rule_based |= a.alive() && a.rule_based;
  if (any_rule_based) {
    if (!traffic_) traffic_ = make_idm_traffic();
    traffic_->observe(*this);
    for (size_t i = 0; i < agents_.size(); ++i)
      if (agents_[i].alive() && agents_[i].rule_based)
        pending_[i] = traffic_->act(*this, agents_[i]);
  }
  for (size_t i = 0; i < agents_.size(); ++i) {
    AgentState& a = agents_[i];
    if (!a.alive()) continue;
    const Action act = clipped(pending_[i]);
    a.action_before_last[0] = a.last_action[0];
    a.action_before_last[1] = a.last_action[1];
    a.last_action[0] = act.steering;
    a.last_action[1] = act.throttle;
    physics_->set_control(a.vehicle, control_for(act, a.speed_kmh, physics_->params(),
                                                 a.engine_force, a.brake_force));
  }
}

void Scene::step_physics_only(std::span<const AgentAction> actions) {
  apply_actions(actions);
  for (int k = 0; k < config_.substeps; ++k) physics_->substep(config_.physics_dt);
  for (AgentState& a : agents_) {
    if (!a.alive()) continue;
    a.speed_kmh = physics_->state(a.vehicle).speed * 3.6;
  }
}

const StepResult& Scene::step(std::span<const AgentAction> actions) {
  if (result_.episode_done)
    throw std::logic_error("Scene::step after the episode ended; call reset()");
  if (!physics_) throw std::logic_error("Scene::step before reset()");
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  apply_actions(actions);
  result_agent_index_.clear();
  for (size_t i = 0; i < agents_.size(); ++i) {
    AgentState& a = agents_[i];
    a.spawned_now = false;
    if (!a.alive()) continue;
    a.crashed = false;
    a.hit_vehicle = false;
    a.last_x = a.x;
    a.last_y = a.y;
    a.last_heading = a.heading;
    a.last_lagged_heading = a.lagged_heading;
    if (!a.rule_based) result_agent_index_.push_back(static_cast<int>(i));
  }
  std::fill(vehicle_to_agent_.begin(), vehicle_to_agent_.end(), -1);
  for (size_t i = 0; i < agents_.size(); ++i) {
    const int v = agents_[i].vehicle;
    if (v >= static_cast<int>(vehicle_to_agent_.size())) vehicle_to_agent_.resize(v + 1, -1);
    vehicle_to_agent_[v] = static_cast<int>(i);
  }
  const auto t_physics = Clock::now();
  for (int k = 0; k < config_.substeps; ++k) {
    if (k + 1 == config_.substeps)
      for (AgentState& a : agents_)
        if (a.alive()) a.lagged_heading = physics_->state(a.vehicle).heading;
    physics_->substep(config_.physics_dt);
    for (auto [h0, h1] : physics_->contacts()) {
      const bool two_vehicles = h0 >= 0 && h1 >= 0;  // else a booth (handle -1 - index)
      for (int h : {h0, h1}) {
        if (h < 0 || h >= static_cast<int>(vehicle_to_agent_.size())) continue;
        const int idx = vehicle_to_agent_[h];
        if (idx >= 0 && agents_[idx].alive()) {
          agents_[idx].crashed = true;
          agents_[idx].hit_vehicle |= two_vehicles;
        }
      }
    }
  }
  timings_.physics_s += std::chrono::duration<double>(Clock::now() - t_physics).count();
  const bool truncate = episode_step_ + 1 >= 5 * config_.horizon;
  for (AgentState& a : agents_) {
    if (!a.alive()) continue;
    const VehicleState s = physics_->state(a.vehicle);
    a.x = s.x;
    a.y = s.y;
    a.heading = s.heading;
    a.speed_kmh = s.speed * 3.6;
    a.steering = s.steering;
    a.z = s.z;
    ++a.age;
    update_localization(a);
    compute_reward_and_termination(a);
    if (truncate && a.termination == Termination::kNone) a.termination = Termination::kMaxStep;
  }
  // Obstacles that have waited their delay_done steps leave the world.
  for (AgentState& a : agents_) {
    if (a.phase == AgentPhase::kObstacle && --a.dead_timer <= 0) {
      physics_->remove_vehicle(a.vehicle);
      a.phase = AgentPhase::kGone;
    }
  }
  // Agents that ended in this step: crashed and out-of-road ones stay as static obstacles.
  for (AgentState& a : agents_) {
    if (!a.alive() || a.termination == Termination::kNone) continue;
    counts_[a.rule_based].ended.add(a.termination);
    rules_->on_end(*network_, a);
    const bool stays =
        (a.termination == Termination::kCrash || a.termination == Termination::kOutOfRoad) &&
        config_.delay_done > 0;
    if (stays) {
      physics_->freeze_vehicle(a.vehicle);
      a.phase = AgentPhase::kObstacle;
      a.dead_timer = config_.delay_done;
    } else {
      physics_->remove_vehicle(a.vehicle);
      a.phase = AgentPhase::kGone;
    }
  }
  ++episode_step_;
  if (config_.respawn && episode_step_ < config_.horizon) respawn();
  finish_result();
  // Drop agents that left the world; their ids stay unused.
  size_t w = 0;
  for (size_t i = 0; i < agents_.size(); ++i) {
    if (agents_[i].phase == AgentPhase::kGone) {
      id_to_index_[agents_[i].id] = -1;
      continue;
    }
    if (w != i) agents_[w] = agents_[i];
    id_to_index_[agents_[w].id] = static_cast<int>(w);
    ++w;
  }
  agents_.resize(w);
  timings_.step_s += std::chrono::duration<double>(Clock::now() - t_start).count();
  return result_;
}

void Scene::update_localization(AgentState& a) {
  const RoadNetwork& net = *network_;
  const Vec2 p{a.x, a.y};
  const std::vector<int>& route = *a.route;
  LaneRef ref = net.locate_on_road(route[a.route_pos], p);
  if (!ref.valid() && a.route_pos + 1 < static_cast<int>(route.size())) {
    const LaneRef next = net.locate_on_road(route[a.route_pos + 1], p);
    if (next.valid()) {
      ++a.route_pos;
      ref = next;
    }
  }
  a.on_route = ref.valid();
  if (!ref.valid()) ref = net.locate(p);
  a.road = ref.road;
  a.lane = ref.lane;
  a.coord = ref.coord;
}

namespace {
constexpr double kLineBodyHalfWidth = 0.15 / 4;  // MetaDrive's LANE_LINE_WIDTH / 4
}  // namespace

OutOfRoadCause Scene::continuous_line_touched(const AgentState& a) const {
  const Lane& lane = network_->road(a.road).lanes[a.lane];
  auto counts = [&](LineType t) {
    return t == LineType::kContinuousYellow
               ? out_of_road_.yellow_line
               : is_continuous(t) && out_of_road_.white_line;  // white, and the sidewalk's edge
  };
  const bool left = counts(lane.left_line), right = counts(lane.right_line);
  if (!left && !right) return OutOfRoadCause::kNone;
  const VehicleParams& p = physics_->params();
  const Vec2 u = unit_vector(a.heading), n = u.left_normal();
  const Vec2 c{a.x, a.y};
  const double hl = 0.5 * p.chassis_length, hw = 0.5 * p.chassis_width;
  // MetaDrive's continuous lines are bodies LANE_LINE_WIDTH / 2 = 0.075 m wide: the chassis
  // touches one 0.0375 m before the line's centre.
  const double half =
      0.5 * lane.width() - (config_.line_contact_at_centre ? 0.0 : kLineBodyHalfWidth);
  auto cause = [](LineType t) {
    return t == LineType::kContinuousYellow ? OutOfRoadCause::kYellowLine
                                            : OutOfRoadCause::kWhiteLine;
  };
  for (double su : {-hl, hl}) {
    for (double sn : {-hw, hw}) {
      const LaneCoord lc = lane.local(c + u * su + n * sn);
      // A corner beyond either end of the lane is over the next or previous lane, whose lines
      // may differ (the yellow line of an arm stops at the junction box).
      if (lc.s < 0.0 || lc.s > lane.length()) continue;
      if (left && lc.l > half) return cause(lane.left_line);
      if (right && lc.l < -half) return cause(lane.right_line);
    }
  }
  return OutOfRoadCause::kNone;
}

void Scene::compute_reward_and_termination(AgentState& a) {
  const RoadNetwork& net = *network_;
  const std::vector<int>& route = *a.route;
  const Vec2 p{a.x, a.y}, last{a.last_x, a.last_y};
  // The scene's own rules first (Tollgate: leaving the toll block before the wait is over).
  const bool broke_rule = rules_->breaks_rule(net, a);
  const bool at_destination = a.on_route && a.route_pos + 1 == static_cast<int>(route.size());
  const Road& here = net.road(std::max(a.road, 0));
  const double success_s =
      here.success_s >= 0 ? here.success_s : here.lanes[std::max(a.lane, 0)].length() - 5.0;
  const bool success = at_destination && a.coord.s >= success_s;
  // Success first; then off every lane, a continuous line, or the scene's rule.
  a.out_cause = success                                ? OutOfRoadCause::kNone
                : a.road < 0 && out_of_road_.off_lanes ? OutOfRoadCause::kOffLanes
                : a.road < 0                           ? OutOfRoadCause::kNone
                                                       : continuous_line_touched(a);
  if (!success && a.out_cause == OutOfRoadCause::kNone && sidewalks_) {
    const VehicleParams& vp = physics_->params();
    if (sidewalks_->touches(a.x, a.y, a.heading, 0.5 * vp.chassis_length, 0.5 * vp.chassis_width))
      a.out_cause = OutOfRoadCause::kSidewalk;
  }
  const bool off_road = a.out_cause != OutOfRoadCause::kNone;
  if (!success && !off_road && broke_rule) a.out_cause = OutOfRoadCause::kSceneRule;
  Termination t = Termination::kNone;
  if (success) {
    t = Termination::kSuccess;
  } else if (a.out_cause != OutOfRoadCause::kNone) {
    t = Termination::kOutOfRoad;
  } else if (a.crashed) {
    t = Termination::kCrash;
  } else if (a.age >= config_.max_agent_steps) {
    t = Termination::kMaxStep;
  }
  a.termination = t;
  const bool penalised = t == Termination::kNone || rules_->penalised(a, t, off_road);
  // Reference lane: the current lane if it is on the route's current road, else lane 0 of it.
  const Road& road = net.road(a.current_route_road());
  const Lane& ref = a.on_route ? road.lanes[a.lane] : road.lanes[0];
  const double s_now = ref.local(p).s, s_last = ref.local(last).s;
  const RewardConfig& rc = config_.reward;
  switch (penalised ? t : Termination::kNone) {
    case Termination::kSuccess:
      a.reward = static_cast<float>(rc.success_reward);
      break;
    case Termination::kCrash:
      a.reward = static_cast<float>(-rc.crash_penalty);
      break;
    case Termination::kOutOfRoad:
      a.reward = static_cast<float>(-rc.out_of_road_penalty);
      break;
    default:
      if (!rules_->dense_reward(a, physics_->params().max_speed_kmh, a.reward)) {
        a.reward =
            static_cast<float>(rc.progress_weight * (s_now - s_last) +
                               rc.speed_weight * a.speed_kmh / physics_->params().max_speed_kmh);
      }
  }
  double done_length = 0.0;
  for (int k = 0; k < a.route_pos; ++k) done_length += net.road(route[k]).lanes[0].length();
  const double frac = std::clamp(s_now / ref.length(), 0.0, 1.0);
  a.progress = std::clamp((done_length + frac * road.lanes[0].length()) / a.route_length, 0.0, 1.0);
  if (t == Termination::kSuccess) a.progress = 1.0;
}

bool Scene::slot_free(const SpawnSlot& slot) const {
  const Lane& lane = network_->road(slot.road).lanes[slot.lane];
  const Vec2 c = lane.position(slot.s);
  const Obstacle box = Obstacle::box(c.x, c.y, lane.heading_at(slot.s), RoadNetwork::kSlotSpacing,
                                     RoadNetwork::kSlotWidth);
  const VehicleParams& p = physics_->params();
  for (const AgentState& a : agents_) {
    if (a.phase == AgentPhase::kGone) continue;
    if (boxes_overlap(box, Obstacle::box(a.x, a.y, a.heading, p.chassis_length, p.chassis_width)))
      return false;
  }
  return true;
}

bool Scene::spawnable(const SpawnSlot& slot) const {
  return slot.index == 0 && slot_free(slot) && rules_->may_respawn(*network_, slot);
}

void Scene::adopt_respawned(int road) {
  ++respawns_by_road_[road];
  rules_->on_respawn(agents_.back());
  if (!agents_.back().rule_based)
    result_agent_index_.push_back(static_cast<int>(agents_.size()) - 1);
}

void Scene::respawn() {
  // The population is capped at num_agents vehicles in the world (alive plus obstacles), as
  // the reference simulator's fixed vehicle pool does: a new agent needs a free vehicle and a
  // free upstream slot.
  int in_world = 0;
  for (const AgentState& a : agents_) in_world += a.phase != AgentPhase::kGone;
  if (respawn_one_random_) {
    if (in_world >= config_.num_agents) return;
    free_slots_.clear();
    for (const SpawnSlot& slot : network_->spawn_slots(config_.spawn_slots_from_road_start))
      if (spawnable(slot)) free_slots_.push_back(&slot);
    if (free_slots_.empty()) return;
    const SpawnSlot& slot = *free_slots_[rng_.uniform_int(free_slots_.size())];
    if (spawn(slot.road, slot.lane, slot.s, 0.0, 0.0, 0.0, -1)) adopt_respawned(slot.road);
    return;
  }
  for (const SpawnSlot& slot : network_->spawn_slots(config_.spawn_slots_from_road_start)) {
    if (in_world >= config_.num_agents) return;
    if (!spawnable(slot)) continue;
    const double ds = rng_.uniform(-1.0, 1.0);
    const double dl = rng_.uniform(-0.25, 0.25);
    if (!spawn(slot.road, slot.lane, slot.s + ds, dl, 0.0, 0.0, -1)) continue;
    ++in_world;
    adopt_respawned(slot.road);
  }
}

namespace {
constexpr double kLidarHeight = 1.2;  // MetaDrive's Lidar.DEFAULT_HEIGHT
}  // namespace

void Scene::build_obstacles() {
  // Static boxes (booths) first, then every vehicle body.
  obstacles_.assign(static_obstacles_.begin(), static_obstacles_.end());
  obstacle_of_agent_.assign(agents_.size(), -1);
  const VehicleParams& p = physics_->params();
  for (size_t i = 0; i < agents_.size(); ++i) {
    const AgentState& a = agents_[i];
    if (a.phase == AgentPhase::kGone) continue;
    // MetaDrive's lidar is a ray test in a plane 1.2 m above the ground: a vehicle still
    // falling after its placement is above it.
    if (!config_.lidar_sees_every_height &&
        (a.z > kLidarHeight || a.z + p.chassis_height < kLidarHeight))
      continue;
    obstacle_of_agent_[i] = static_cast<int>(obstacles_.size());
    obstacles_.push_back(Obstacle::box(a.x, a.y, a.heading, p.chassis_length, p.chassis_width));
  }
}

void Scene::finish_result() {
  build_obstacles();
  const size_t n = result_agent_index_.size();
  if (obs_buffer_.size() < n * obs_dim_) obs_buffer_.resize(2 * n * obs_dim_);
  result_.agents.resize(n);
  int alive = 0, obstacles = 0;
  for (const AgentState& a : agents_) {
    alive += a.alive() && a.termination == Termination::kNone;
    obstacles += a.phase == AgentPhase::kObstacle;
  }
  for (size_t k = 0; k < n; ++k) {
    const AgentState& a = agents_[result_agent_index_[k]];
    float* row = obs_buffer_.data() + k * obs_dim_;
    write_observation(a, row, obstacle_of_agent_[result_agent_index_[k]]);
    AgentStep& st = result_.agents[k];
    st.id = a.id;
    st.obs = row;
    st.reward = a.spawned_now ? 0.0f : a.reward;
    st.done = a.termination != Termination::kNone;
    st.spawned = a.spawned_now;
    st.info = {a.termination, a.x,   a.y,        a.heading, a.speed_kmh,           a.out_cause,
               a.progress,    a.age, a.on_route, a.road,    a.current_route_road()};
  }
  result_.episode_step = episode_step_;
  const int h = config_.horizon;
  result_.episode_done = (episode_step_ >= h && alive == 0) || episode_step_ >= 5 * h ||
                         (alive == 0 && obstacles == 0);
}

void Scene::alive_agents(std::vector<AgentId>& out) const {
  out.clear();
  for (const AgentState& a : agents_)
    if (a.alive() && a.termination == Termination::kNone && !a.rule_based) out.push_back(a.id);
}

int Scene::num_alive() const {
  int n = 0;
  for (const AgentState& a : agents_)
    n += a.alive() && a.termination == Termination::kNone && !a.rule_based;
  return n;
}

void Scene::agents_within(AgentId id, double radius, std::vector<AgentId>& out) const {
  out.clear();
  const AgentStep* self = nullptr;
  for (const AgentStep& s : result_.agents)
    if (s.id == id) self = &s;
  if (!self) return;
  const RadiusQuery near(self->info.x, self->info.y, radius);
  for (const AgentStep& s : result_.agents)
    if (s.id != id && near.contains(s.info.x, s.info.y)) out.push_back(s.id);
}

const AgentState* Scene::agent(AgentId id) const {
  if (id < 0 || id >= static_cast<int>(id_to_index_.size())) return nullptr;
  const int idx = id_to_index_[id];
  return idx < 0 ? nullptr : &agents_[idx];
}

void Scene::vehicles(std::vector<VehicleView>& out) const {
  out.clear();
  const VehicleParams& p = physics_->params();
  for (const AgentState& a : agents_) {
    if (a.phase == AgentPhase::kGone) continue;
    out.push_back({a.id, a.x, a.y, a.heading, p.chassis_length, p.chassis_width, a.speed_kmh,
                   a.phase == AgentPhase::kObstacle, a.termination, a.rule_based, a.z});
  }
}

}  // namespace copo::sim
