#pragma once
// Reference actions without a trained policy, for benchmarks and pictures: the one "sinusoid"
// that copo_sim_bench (its reference load) and copo_render share.
#include <cmath>

#include "sim/agent_state.h"

namespace copo::sim {

// Full throttle with a small steering sinusoid, phase-shifted per agent: agents drive, crash and
// succeed.
inline Action sinusoid_action(AgentId id, int t) {
  return {static_cast<float>(0.1 * std::sin(0.1 * t + 0.7 * id)), 1.0f};
}

}  // namespace copo::sim
