#pragma once
// The driver of a scene's rule-based vehicles (mixed populations, idm_fraction > 0). A Scene is
// given one, or builds the default (make_idm_traffic(), the IDM driver) when it first needs it.
#include <memory>

#include "sim/agent_state.h"

namespace copo::sim {

class Scene;

class BackgroundTraffic {
 public:
  virtual ~BackgroundTraffic() = default;
  // The step's snapshot of the world; called once per step before act().
  virtual void observe(const Scene& scene) = 0;
  // The action of one rule-based vehicle of `scene`.
  virtual Action act(const Scene& scene, const AgentState& vehicle) = 0;
};

// The IDM driver (sim/idm_driver.h) with its default parameters.
std::unique_ptr<BackgroundTraffic> make_idm_traffic();

}  // namespace copo::sim
