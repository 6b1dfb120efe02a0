#pragma once
// A scene's rule hooks: where agents may go, what else ends them, what the dense reward is, and
// the extra observation values. The generic Scene calls them at fixed points of reset() and
// step(); a scene plug-in overrides what it changes. One instance per Scene holds that scene's
// per-episode rule state (Parking Lot: who holds which space; Tollgate: the steps waited).
#include <vector>

#include "sim/agent_state.h"
#include "sim/road_network.h"

namespace copo::sim {

class SceneRules {
 public:
  virtual ~SceneRules() = default;

  // --- Spawn and destination ---
  // A new episode begins: forget every rule state.
  virtual void reset(const RoadNetwork& /*net*/) {}
  // Initial placement: slots for which this is true are filled first (their order kept).
  virtual bool spawns_first(const RoadNetwork& /*net*/, const SpawnSlot& /*slot*/) const {
    return false;
  }
  // Destinations an agent spawned on `road` may be sent to (one is drawn at random).
  virtual void destinations(const RoadNetwork& net, int road, std::vector<int>& out) const {
    out = net.reachable_destinations(road);
  }
  // Agent `id` is being placed with this destination; throws std::invalid_argument when the
  // rules forbid it (a hand-placed agent sent to a parking space that is already taken).
  virtual void on_destination(const RoadNetwork& /*net*/, int /*destination*/, AgentId /*id*/) {}
  // A respawn may use this free upstream slot.
  virtual bool may_respawn(const RoadNetwork& /*net*/, const SpawnSlot& /*slot*/) const {
    return true;
  }
  // The agent was just respawned (not placed by reset()).
  virtual void on_respawn(const AgentState& /*agent*/) {}
  // The agent ended (any termination) and leaves its destination.
  virtual void on_end(const RoadNetwork& /*net*/, const AgentState& /*agent*/) {}

  // --- Termination and reward ---
  // Called each step before the generic checks (success, off road, crash, age) with the
  // agent's new localisation; updates rule state. True ends the agent as out of road.
  virtual bool breaks_rule(const RoadNetwork& /*net*/, AgentState& /*agent*/) { return false; }
  // Whether termination `t` carries its terminal reward or penalty; false leaves the step's
  // dense reward. `off_road`: the agent left the road (rather than broke a scene rule).
  virtual bool penalised(const AgentState& /*agent*/, Termination /*t*/, bool /*off_road*/) const {
    return true;
  }
  // Replaces the generic dense reward (progress and speed) when it returns true.
  virtual bool dense_reward(const AgentState& /*agent*/, double /*max_speed_kmh*/,
                            float& /*reward*/) const {
    return false;
  }

  // --- Observation ---
  // Writes the scene's ObservationLayout::rule_values values after the lidar.
  virtual void write_observation(const AgentState& /*agent*/, float* /*out*/) const {}

  // --- For the rule-based driver ---
  // The vehicle must stand where it is (the Tollgate's wait in the open gate).
  virtual bool holds(const AgentState& /*agent*/) const { return false; }
  // Vehicles approach this road slowly (the toll block).
  virtual bool slow_approach(const Road& /*road*/) const { return false; }
};

}  // namespace copo::sim
