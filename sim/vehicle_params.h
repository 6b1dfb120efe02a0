#pragma once
// Vehicle constants (sim.md section 2). Plain data so that a scene config may override them.
namespace copo::sim {

struct VehicleParams {
  double chassis_width = 1.852;
  double chassis_length = 4.51;
  double chassis_height = 1.19;
  double mass = 1100.0;
  double wheel_radius = 0.313;
  double wheel_lateral = 0.815;  // |x| of the wheel connection points
  double wheel_front = 1.05234;  // +y of the front connection points
  double wheel_rear = 1.4166;    // -y of the rear connection points
  double wheel_height = 0.113;   // connection points above the chassis floor (body origin)
  double suspension_rest = 0.4;
  double suspension_travel_cm = 15.0;
  double suspension_stiffness = 40.0;
  double damping_relaxation = 4.8;
  double damping_compression = 1.2;
  double friction_slip = 0.9;
  double roll_influence = 0.5;
  double max_suspension_force = 6000.0;
  double ground_friction = 0.9;
  double gravity = 9.81;
  double max_steer_deg = 40.0;
  double engine_force = 800.0;  // per wheel at full throttle (with uniform vehicles)
  // MetaDrive 0.2.5's multi-agent scenes spawn its DefaultVehicle, whose forces are drawn per
  // vehicle from one uniform u: engine 750 + 100 u, brake 80 + 100 u (N per wheel).
  double engine_force_min = 750.0, brake_force_min = 80.0, force_spread = 100.0;
  double idle_brake = 2.0;      // brake while throttle >= 0
  double brake_force = 150.0;   // per wheel at full brake
  double max_speed_kmh = 80.0;  // engine cut above this
  bool allow_reverse = false;   // Parking Lot: negative throttle drives backwards
  // Height of the chassis floor (the body origin) when a vehicle is placed: MetaDrive 0.2.5
  // puts it at HEIGHT / 2 + 1 m and lets it fall onto its wheels (about 0.45 s before the
  // wheels bite). Negative: at rest on the suspension at once.
  double spawn_height = 0.5 * chassis_height + 1.0;
};

}  // namespace copo::sim
