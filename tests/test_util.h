#pragma once
// Helpers shared by the simulator tests.
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "common/vec2.h"
#include "sim/scene.h"

namespace copo::test {

// Independent lidar reference: intersects each ray with the four edges of every rectangle.
inline double ray_rectangle_distance(Vec2 o, Vec2 d, const sim::VehicleView& v) {
  const Vec2 u = unit_vector(v.heading), n = u.left_normal();
  const Vec2 c{v.x, v.y};
  const double hl = 0.5 * v.length, hw = 0.5 * v.width;
  const Vec2 corners[4] = {c + u * hl + n * hw, c - u * hl + n * hw, c - u * hl - n * hw,
                           c + u * hl - n * hw};
  // Inside: distance 0.
  const Vec2 rel = o - c;
  if (std::abs(rel.dot(u)) <= hl && std::abs(rel.dot(n)) <= hw) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const Vec2 p = corners[k], e = corners[(k + 1) % 4] - corners[k];
    const double den = d.cross(e);
    if (std::abs(den) < 1e-15) continue;
    const Vec2 w = p - o;
    const double t = w.cross(e) / den;
    const double s = w.cross(d) / den;
    if (t >= 0 && s >= -1e-12 && s <= 1 + 1e-12) best = std::min(best, t);
  }
  return best;
}

// Vehicles the lidar's plane, 1.2 m above the ground, does not cut (falling after a placement)
// are not seen, unless every_height.
inline std::vector<double> brute_force_lidar(Vec2 o, double heading, int rays, double range,
                                             const std::vector<sim::VehicleView>& vehicles,
                                             sim::AgentId skip, bool every_height = false) {
  std::vector<double> out(rays, 1.0);
  for (int i = 0; i < rays; ++i) {
    const Vec2 d = unit_vector(heading - i * 2.0 * kPi / rays);
    for (const auto& v : vehicles) {
      if (v.id == skip) continue;
      if (!every_height && (v.z > 1.2 || v.z + 1.19 < 1.2)) continue;
      const double t = ray_rectangle_distance(o, d, v);
      if (t < range) out[i] = std::min(out[i], t / range);
    }
  }
  return out;
}

// A scene config without respawning, for hand-placed agents.
inline sim::SceneConfig lone_config(const std::string& scene) {
  sim::SceneConfig c;
  c.scene = scene;
  c.respawn = false;
  return c;
}

inline const sim::AgentStep* find_step(const sim::StepResult& r, sim::AgentId id) {
  for (const auto& a : r.agents)
    if (a.id == id) return &a;
  return nullptr;
}

// Steps `scene` with `policy` (a callable filling a vector of actions) until agent `id` is done
// or `max_steps` pass; returns its last step, or nullopt when it never ended.
template <typename Policy>
std::optional<sim::AgentStep> drive_until_done(sim::Scene& scene, sim::AgentId id, int max_steps,
                                               Policy&& policy) {
  std::vector<sim::AgentAction> acts;
  for (int t = 0; t < max_steps; ++t) {
    policy(scene, acts);
    if (const sim::AgentStep* a = find_step(scene.step(acts), id); a && a->done) return *a;
  }
  return std::nullopt;
}

inline int find_road(const sim::RoadNetwork& net, const std::string& name) {
  for (const auto& r : net.roads())
    if (r.name == name) return r.id;
  return -1;
}

}  // namespace copo::test
