#pragma once
// Per-agent dynamic state inside a scene's world state, and the public step types.
#include <cstdint>
#include <vector>

#include "sim/lane.h"

namespace copo::sim {

using AgentId = int32_t;

enum class Termination : uint8_t { kNone, kSuccess, kCrash, kOutOfRoad, kMaxStep };
const char* termination_name(Termination t);
// Why an agent was out of road (the first that holds, in this order): off every lane, over a
// continuous yellow line, over a continuous white line (scenes where that counts), or the
// scene's own rule (Tollgate: leaving the toll block early).
// kSidewalk: the footprint touched a sidewalk body (road network version 2; sim/sidewalks.h).
enum class OutOfRoadCause : uint8_t {
  kNone,
  kOffLanes,
  kYellowLine,
  kWhiteLine,
  kSceneRule,
  kSidewalk
};
inline constexpr int kOutOfRoadCauses = 6;
const char* out_of_road_cause_name(OutOfRoadCause c);

struct Action {
  float steering = 0.0f;  // [-1, 1], positive steers left; clipped by the scene
  float throttle = 0.0f;  // [-1, 1], negative brakes
};

struct AgentAction {
  AgentId id = -1;
  Action action;
};

enum class AgentPhase : uint8_t { kAlive, kObstacle, kGone };

struct AgentState {
  AgentId id = -1;
  int vehicle = -1;  // physics handle
  AgentPhase phase = AgentPhase::kAlive;
  Termination termination = Termination::kNone;
  OutOfRoadCause out_cause = OutOfRoadCause::kNone;
  int dead_timer = 0;  // env steps left as a static obstacle

  // Route: roads from the spawn road to the destination road; route_pos indexes it.
  const std::vector<int>* route = nullptr;
  int destination = -1;  // the route's last road
  int route_pos = 0;
  // Where the vehicle's centre is: a lane of the current route road when on_route, else any
  // lane of the network (road = -1 when off every lane).
  int road = -1;
  int lane = -1;
  LaneCoord coord;
  bool on_route = true;

  double x = 0, y = 0, heading = 0, speed_kmh = 0, steering = 0;
  double z = 0;  // height of the chassis floor (a placed vehicle falls onto its wheels)
  double engine_force = 0, brake_force = 0;  // this vehicle's, per wheel (VehicleParams)
  double last_x = 0, last_y = 0, last_heading = 0;
  // The heading one physics substep before the end of this step and of the last one: MetaDrive's
  // yaw rate reads its node's heading, which lags the body by a substep (yaw_rate_from_body).
  double lagged_heading = 0, last_lagged_heading = 0;
  float last_action[2] = {0.0f, 0.0f};
  float action_before_last[2] = {0.0f, 0.0f};  // MetaDrive's observation reads this one
  int age = 0;                                 // env steps since spawn
  bool spawned_now = false;                    // spawned in the current step: reward 0
  bool rule_based = false;   // driven by the scene's rule-based driver (not a learning agent)
  bool crashed = false;      // a contact with another vehicle or a booth in this step's substeps
  bool hit_vehicle = false;  // one of those contacts was with another vehicle
  float reward = 0.0f;
  double route_length = 0;  // sum of lane-0 lengths of the route's roads
  double progress = 0;      // fraction of route_length covered

  int current_route_road() const { return (*route)[route_pos]; }
  bool alive() const { return phase == AgentPhase::kAlive; }
};

}  // namespace copo::sim
