#pragma once
// A simple driver: pure-pursuit steering towards a point ahead on the agent's route lane and a
// proportional speed controller. Used for pictures and tests; it ignores other vehicles (the
// rule-based IDM driver is a separate, later policy).
#include <vector>

#include "sim/scene.h"

namespace copo::sim {

class RouteFollower {
 public:
  explicit RouteFollower(double target_speed_kmh = 30.0, double lookahead_m = 6.0)
      : target_kmh_(target_speed_kmh), lookahead_(lookahead_m) {}
  Action act(const Scene& scene, AgentId id) const;
  // Actions for every alive agent of the scene.
  void act_all(const Scene& scene, std::vector<AgentAction>& out) const;

 private:
  double target_kmh_;
  double lookahead_;
};

}  // namespace copo::sim
