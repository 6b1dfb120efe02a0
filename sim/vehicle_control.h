#pragma once
// An agent's action as the vehicle's controls (sim.md section 2): steering angle, engine force
// and brake per wheel. Shared by the scene and by the trace replay's single-vehicle dynamics.
#include <algorithm>
#include <cmath>

#include "common/vec2.h"
#include "sim/agent_state.h"
#include "sim/physics_world.h"

namespace copo::sim {

// engine_force and brake_force: this vehicle's full-throttle and full-brake force per wheel
// (MetaDrive draws them per vehicle; VehicleParams has the fixed values).
inline VehicleControl control_for(const Action& act, double speed_kmh, const VehicleParams& p,
                                  double engine_force, double brake_force) {
  VehicleControl c;
  c.steering_rad = act.steering * p.max_steer_deg * kDegToRad;
  if (act.throttle >= 0.0f) {
    c.engine_force = speed_kmh < p.max_speed_kmh ? engine_force * act.throttle : 0.0;
    c.brake = p.idle_brake;
  } else if (p.allow_reverse) {
    c.engine_force = engine_force * act.throttle;
    c.brake = 0.0;
  } else {
    c.engine_force = 0.0;
    c.brake = brake_force * -act.throttle;
  }
  return c;
}

// Actions are clipped to [-1, 1]; NaN actions become 0 rather than poisoning the physics.
inline Action clipped(Action a) {
  auto clip = [](float v) { return std::isfinite(v) ? std::clamp(v, -1.0f, 1.0f) : 0.0f; };
  return {clip(a.steering), clip(a.throttle)};
}

}  // namespace copo::sim
