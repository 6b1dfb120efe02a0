#pragma once
// The rule-based driver (sim.md section 6): IDM car following on the route's lanes, PID steering
// on heading and lateral offset, forced lane changes where the road loses lanes or a lane is
// blocked (toll booths), optional overtaking, and in the Tollgate a stop in the open gate for the
// required wait. It is a policy object: the Scene uses it for its rule-based vehicles, and tools
// use it as a baseline for learning agents.
#include <vector>

#include "sim/background_traffic.h"
#include "sim/scene.h"

namespace copo::sim {

struct IdmParams {
  // IDM; target speeds in km/h, distances in metres (see act() for the units of the gap).
  double target_kmh = 30.0;
  double creep_kmh = 5.0;
  double d0 = 10.0;
  double time_headway = 1.5;
  double delta = 10.0;
  double acc = 1.0;
  double dec = 5.0;
  double lookahead = 30.0;
  // Steering PIDs: heading error to the lane direction 1 m ahead, and lateral offset.
  double heading_kp = 1.7, heading_ki = 0.01, heading_kd = 3.5;
  double lateral_kp = 0.3, lateral_ki = 0.002, lateral_kd = 0.05;
  // Lane changes.
  double back_gap = 15.0, front_gap = 5.0;
  // Optional overtaking after 50 steps in a lane (straight lanes only). Off by default: in the
  // dense junction traffic of these scenes it caused more side crashes than it saved time.
  bool overtake = false;
  int overtake_after_steps = 50;
  double overtake_speed_gain_kmh = 10.0;
  // Our addition: at most 3 m/s^2 of lateral acceleration in curves, so that the 4 m arcs of
  // the Parking Lot and the U-turns are driven rather than slid off.
  double max_lateral_acc = 3.0;
  double min_turn_radius = 3.5;  // lane centre radius the car can follow (wheelbase 2.47 m, 40 deg)
};

class IdmDriver : public BackgroundTraffic {
 public:
  explicit IdmDriver(IdmParams params = {}) : p_(params) {}

  // Takes the step's snapshot of every body in the world; call once per step before act().
  void observe(const Scene& scene) override;
  Action act(const Scene& scene, const AgentState& agent) override;
  // observe() + act() for every learning agent that is alive (a baseline policy).
  void act_all(const Scene& scene, std::vector<AgentAction>& out);

  // Lane the driver is currently steering to, for tests (-1 if it has not driven agent `id`).
  int target_lane(AgentId id) const;

 private:
  struct Body {
    AgentId id;
    double x, y, heading, speed_kmh, half_length;
    const AgentState* state;  // nullptr for static boxes
  };
  struct Memory {
    bool known = false;
    int road = -1;
    int target = 0;
    int steps_in_lane = 0;
    double heading_integral = 0, heading_prev = 0;
    double lateral_integral = 0, lateral_prev = 0;
  };
  struct Gap {
    double distance = 1e9;  // bumper to bumper
    double speed_kmh = 0.0;
    bool found = false;
  };
  // The nearest body ahead (or behind, `ahead` false) on lane `lane` of route position `pos`
  // and the route's following roads, measured from the agent.
  Gap scan(const Scene& scene, const AgentState& a, int pos, int lane, bool ahead) const;
  // A lane the car cannot use: a toll booth stands in it, or it turns tighter than the car can
  // (the intersection's inner U-turn lane).
  bool lane_blocked(const Scene& scene, int road, int lane) const;
  // A stop line before the first crossing or merge ahead where another vehicle arrives first.
  Gap yield_gap(const Scene& scene, const AgentState& a, int pos, int lane) const;
  Memory& memory(AgentId id);

  IdmParams p_;
  std::vector<Body> bodies_;
  std::vector<VehicleView> views_;  // reused every step
  std::vector<Memory> memory_;
};

}  // namespace copo::sim
