#pragma once
// The Tollgate's rules (sim.md): inside the toll block (the booth section, zone 0) an agent
// must wait 30 steps; leaving earlier is out of road, and driving above 3 km/h there makes the
// dense reward a penalty. Its observation ends with two flags: inside the block, waited long
// enough. tollgate_metadrive_rules reproduces MetaDrive 0.2.5's variant: respawned agents share
// one wait counter, and leaving early or touching a booth ends an agent without a penalty.
#include <vector>

#include "sim/scene_rules.h"

namespace copo::sim {

class TollgateRules : public SceneRules {
 public:
  static constexpr int kWaitSteps = 30;
  static constexpr double kSpeedLimitKmh = 3.0;
  static constexpr double kOverspeedWeight = 0.5;

  explicit TollgateRules(bool metadrive_rules) : metadrive_rules_(metadrive_rules) {}

  // Env steps agent `id` has spent inside the block (-1: not entered yet).
  int steps_inside(AgentId id) const;
  bool inside(AgentId id) const;

  void reset(const RoadNetwork& net) override;
  void on_destination(const RoadNetwork& net, int destination, AgentId id) override;
  void on_respawn(const AgentState& agent) override;
  bool breaks_rule(const RoadNetwork& net, AgentState& agent) override;
  bool penalised(const AgentState& agent, Termination t, bool off_road) const override;
  bool dense_reward(const AgentState& agent, double max_speed_kmh, float& reward) const override;
  void write_observation(const AgentState& agent, float* out) const override;
  bool holds(const AgentState& agent) const override;
  bool slow_approach(const Road& road) const override;

 private:
  struct Wait {
    int steps = -1;  // -1: not entered yet
    bool inside = false;
    bool shares_counter = false;  // metadrive rules: a respawned agent
  };
  const Wait& wait(AgentId id) const { return waits_.at(id); }
  bool metadrive_rules_;
  std::vector<Wait> waits_;  // by agent id
  int shared_steps_ = 0;     // metadrive rules: the respawned agents' shared counter
};

}  // namespace copo::sim
