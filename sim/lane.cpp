#include "sim/lane.h"

#include <cmath>

namespace copo::sim {

Lane Lane::straight(Vec2 start, double heading, double length, double width) {
  Lane lane;
  lane.is_arc_ = false;
  lane.start_ = start;
  lane.dir_ = unit_vector(heading);
  lane.length_ = length;
  lane.width_ = width;
  return lane;
}

Lane Lane::straight_between(Vec2 start, Vec2 end, double width) {
  const Vec2 d = end - start;
  return straight(start, std::atan2(d.y, d.x), d.norm(), width);
}

Lane Lane::arc(Vec2 center, double radius, double start_phase, double sweep, int turn,
               double width) {
  Lane lane;
  lane.is_arc_ = true;
  lane.center_ = center;
  lane.radius_ = radius;
  lane.start_phase_ = start_phase;
  lane.sweep_ = sweep;
  lane.turn_ = turn >= 0 ? 1 : -1;
  lane.length_ = radius * sweep;
  lane.width_ = width;
  return lane;
}

Vec2 Lane::position(double s, double l) const {
  if (!is_arc_) return start_ + dir_ * s + dir_.left_normal() * l;
  const double phase = start_phase_ + turn_ * s / radius_;
  // Left of travel is towards the centre on a left turn and away from it on a right turn.
  const double r = radius_ - turn_ * l;
  return center_ + unit_vector(phase) * r;
}

LaneCoord Lane::local(Vec2 p) const {
  if (!is_arc_) {
    const Vec2 d = p - start_;
    return {d.dot(dir_), d.dot(dir_.left_normal())};
  }
  const Vec2 d = p - center_;
  const double phase = std::atan2(d.y, d.x);
  // Angle travelled from the start, wrapped into a window centred on the arc's middle so that
  // points just before or after the arc get small negative or slightly-too-large s.
  const double half = 0.5 * sweep_;
  const double delta = wrap_angle(turn_ * (phase - start_phase_) - half) + half;
  return {delta * radius_, turn_ * (radius_ - d.norm())};
}

double Lane::heading_at(double s) const {
  if (!is_arc_) return std::atan2(dir_.y, dir_.x);
  return start_phase_ + turn_ * (s / radius_ + 0.5 * kPi);
}

bool Lane::contains(Vec2 p) const { return contains(local(p)); }

}  // namespace copo::sim
