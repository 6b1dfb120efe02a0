// Tollgate: 3 lanes per direction. Along x: entry 0-70 (3 lanes), widening 70-105 (3 -> 8),
// straight 105-107, toll block 107-117 (8 lanes, every line continuous, 3 km/h limit),
// narrowing 117-152 (8 -> 3), exit 152-222. Booths (10 x 3.5 x 5 m) stand at x = 112 on lanes
// 1, 3, 5, 7 of both directions; lanes 0, 2, 4, 6 are the gates.
#include "sim/scenes/tollgate.h"

#include "sim/scene_catalog.h"
#include "sim/scene_config.h"
#include "sim/scenes/corridor.h"

namespace copo::sim {
namespace {

constexpr double kLength = 222.0;
constexpr int kTollBlock = 0;  // the zone of the booth sections

// Road network version 2 (MetaDrive's): lanes 0-2 go straight through the widening and the
// narrowing with no lines between them, and lanes 3-7 open out of lane 2 and close into it as
// S-curves of their own without lines; version 1: one fanned road with broken lines.
std::shared_ptr<const RoadNetwork> build_tollgate(int version) {
  auto net = std::make_shared<RoadNetwork>("tollgate");
  const auto Y = LineType::kContinuousYellow;
  const auto W = LineType::kContinuousWhite;
  const auto B = LineType::kBroken;
  const std::vector<double> three{0, 1, 2}, eight{0, 1, 2, 3, 4, 5, 6, 7};
  const std::vector<double> fanned{0, 1, 2, 2, 2, 2, 2, 2};  // lanes 3-7 open out of lane 2
  const std::vector<std::pair<int, int>> open{{2, 3}, {2, 4}, {2, 5}, {2, 6}, {2, 7}};
  const std::vector<std::pair<int, int>> close{{3, 2}, {4, 2}, {5, 2}, {6, 2}, {7, 2}};
  const bool md = version >= 2;
  // Both directions share the sections in x (the booths stand at x = 112 for both), so the
  // opposite direction meets them in reverse: it widens over 152-117 and narrows over 105-70.
  {
    CorridorBuilder c(*net, +1, "east_");
    const int entry = c.section("entry", 0, 70, three, three, Y, B, W);
    if (md) {
      c.shift("widen", 70, 105, 3, open, Y, W);
    } else {
      c.section("widen", 70, 105, fanned, eight, Y, B, W);
    }
    c.section("approach", 105, 107, eight, eight, Y, B, W);
    const int block = c.section("toll_block", 107, 117, eight, eight, Y, W, W);
    if (md) {
      c.shift("narrow", 117, 152, 3, close, Y, W);
    } else {
      c.section("narrow", 117, 152, eight, fanned, Y, B, W);
    }
    const int exit = c.section("exit", 152, kLength, three, three, Y, B, W);
    net->mutable_road(entry).spawn = true;
    // MetaDrive's 10 m lead-in road at the origin (Road: spawn_from, line_split).
    net->mutable_road(entry).spawn_from = net->mutable_road(entry).line_split = 10.0;
    net->mutable_road(exit).destination = true;
    net->mutable_road(block).zone = kTollBlock;
  }
  {
    CorridorBuilder c(*net, -1, "west_");
    const int entry = c.section("entry", kLength, 152, three, three, Y, B, W);
    if (md) {
      c.shift("widen", 152, 117, 3, open, Y, W);
    } else {
      c.section("widen", 152, 117, fanned, eight, Y, B, W);
    }
    const int block = c.section("toll_block", 117, 107, eight, eight, Y, W, W);
    c.section("approach", 107, 105, eight, eight, Y, B, W);
    if (md) {
      c.shift("narrow", 105, 70, 3, close, Y, W);
    } else {
      c.section("narrow", 105, 70, eight, fanned, Y, B, W);
    }
    // From version 3, MetaDrive's destination road ends at x = 10, and the other direction of
    // its 10 m lead-in road follows it.
    const bool tail = version >= 3;
    const int exit = c.section("exit", 70, tail ? 10 : 0, three, three, Y, B, W);
    if (tail) c.section("exit_tail", 10, 0, three, three, Y, B, W);
    net->mutable_road(entry).spawn = true;
    net->mutable_road(exit).destination = true;
    if (!tail) net->mutable_road(exit).line_split = 60.0;  // the lead-in road's other direction
    net->mutable_road(block).zone = kTollBlock;
  }
  if (md) net->mark_road_edges_side();
  net->finalize();
  return net;
}

std::vector<StaticBox> tollgate_booths(const RoadNetwork& net) {
  std::vector<StaticBox> booths;
  for (const Road& r : net.roads()) {
    if (r.zone != kTollBlock) continue;
    for (int k : {1, 3, 5, 7}) {
      const Lane& lane = r.lanes[k];
      const Vec2 c = lane.position(0.5 * lane.length());
      booths.push_back({c.x, c.y, lane.heading_at(0.0), 10.0, kLaneWidth, 5.0});
    }
  }
  return booths;
}

}  // namespace

int TollgateRules::steps_inside(AgentId id) const { return wait(id).steps; }
bool TollgateRules::inside(AgentId id) const { return wait(id).inside; }

void TollgateRules::reset(const RoadNetwork&) {
  waits_.clear();
  shared_steps_ = 0;
}

void TollgateRules::on_destination(const RoadNetwork&, int, AgentId id) {
  if (id >= static_cast<AgentId>(waits_.size())) waits_.resize(id + 1);
}

void TollgateRules::on_respawn(const AgentState& agent) {
  if (!metadrive_rules_) return;
  waits_.at(agent.id).shares_counter = true;
  shared_steps_ = 0;
}

bool TollgateRules::breaks_rule(const RoadNetwork& net, AgentState& a) {
  Wait& w = waits_.at(a.id);
  const bool inside = a.on_route && net.road(a.road).zone == kTollBlock;
  bool left_early = false;
  if (inside) {
    w.steps = w.steps < 0 ? 1 : w.steps + 1;
    if (w.shares_counter) ++shared_steps_;
  } else if (w.inside) {
    left_early = w.steps < kWaitSteps;
  }
  w.inside = inside;
  return left_early;
}

bool TollgateRules::penalised(const AgentState& a, Termination t, bool off_road) const {
  if (!metadrive_rules_) return true;
  // MetaDrive's Tollgate ends an agent that left the block early, or touched a booth, without
  // a penalty.
  if (t == Termination::kOutOfRoad) return off_road;
  if (t == Termination::kCrash) return a.hit_vehicle;
  return true;
}

bool TollgateRules::dense_reward(const AgentState& a, double max_speed_kmh, float& reward) const {
  if (!wait(a.id).inside || a.speed_kmh <= kSpeedLimitKmh) return false;
  reward = static_cast<float>(-kOverspeedWeight * a.speed_kmh / max_speed_kmh);
  return true;
}

void TollgateRules::write_observation(const AgentState& a, float* out) const {
  const Wait& w = wait(a.id);
  out[0] = w.inside ? 1.0f : 0.0f;
  if (metadrive_rules_) {
    const int counter = w.shares_counter ? shared_steps_ : w.steps;
    out[1] = w.inside && counter > kWaitSteps ? 1.0f : 0.0f;
  } else {
    out[1] = w.steps >= kWaitSteps ? 1.0f : 0.0f;
  }
}

bool TollgateRules::holds(const AgentState& a) const {
  const Wait& w = wait(a.id);
  return w.inside && w.steps < kWaitSteps;
}

bool TollgateRules::slow_approach(const Road& road) const { return road.zone == kTollBlock; }

namespace {

SceneSpec tollgate_spec() {
  SceneSpec spec;
  spec.name = "tollgate";
  spec.order = 2;
  spec.default_agents = 40;
  spec.lidar_range = 20.0;
  spec.observation.side_rays = 72;
  spec.observation.side_range = 20.0;
  spec.observation.lane_line_rays = 4;
  spec.observation.lane_line_range = 20.0;
  spec.observation.navigation = false;
  spec.observation.rule_values = 2;
  spec.observation_size = 156;
  // Out of road in the Tollgate is the sidewalk or the yellow line; the continuous white
  // lines of the toll block only keep vehicles in their lanes.
  spec.white_line_out_of_road = false;
  // MultiAgentTollgateEnv._is_out_of_road: a sidewalk, or the yellow line (cross_yellow_line_done).
  spec.metadrive_out_of_road.white_line = false;
  spec.metadrive_out_of_road.off_lanes = false;
  spec.speed_reward_weight = 0.0;
  spec.metadrive_rules_variant = true;
  spec.build_network = build_tollgate;
  spec.build_static_boxes = tollgate_booths;
  spec.make_rules = [](const SceneConfig& c) {
    return std::make_unique<TollgateRules>(c.tollgate_metadrive_rules);
  };
  return spec;
}

const SceneRegistration kRegistration(tollgate_spec());

}  // namespace

}  // namespace copo::sim
