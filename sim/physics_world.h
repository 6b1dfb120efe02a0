#pragma once
// The Bullet side of a scene: raycast vehicles on a flat ground plane. Bullet types stay inside
// physics_world.cpp; callers see integer vehicle handles and plain structs.
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "sim/vehicle_params.h"

namespace copo::sim {

struct VehicleControl {
  double steering_rad = 0.0;  // front wheels, positive steers left
  double engine_force = 0.0;  // per wheel, N
  double brake = 0.0;         // per wheel
};

struct VehicleState {
  double x = 0, y = 0, z = 0;
  double heading = 0;         // direction of the chassis' forward axis, radians CCW from +x
  double vx = 0, vy = 0;      // world-frame horizontal velocity, m/s
  double speed = 0;           // |horizontal velocity|, m/s
  double steering = 0;        // current front-wheel steering angle, radians
  double roll_pitch_cos = 1;  // cosine of the chassis' tilt from upright
};

class PhysicsWorld {
 public:
  explicit PhysicsWorld(const VehicleParams& params);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // Adds a vehicle resting on its suspension at (x, y) facing `heading`, moving at `speed` m/s.
  int add_vehicle(double x, double y, double heading, double speed = 0.0);
  void remove_vehicle(int handle);
  // Turns a vehicle into a static obstacle (no wheels, no motion) that still collides.
  void freeze_vehicle(int handle);
  bool is_frozen(int handle) const;

  // A static box (toll booth) standing on the ground; contacts with it are reported with the
  // handle -1 - index.
  void add_static_box(double x, double y, double heading, double length, double width,
                      double height);

  void set_control(int handle, const VehicleControl& control);
  // One Bullet step of dt seconds; afterwards contacts() lists the touching vehicle pairs.
  void substep(double dt);
  std::span<const std::pair<int, int>> contacts() const { return contacts_; }

  VehicleState state(int handle) const;
  int num_vehicles() const;
  const VehicleParams& params() const { return params_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  VehicleParams params_;
  std::vector<std::pair<int, int>> contacts_;
};

}  // namespace copo::sim
