#pragma once
// One lane: a straight segment or a circular arc with local coordinates (s, l): s along the lane
// from its start, l lateral, positive to the left of the direction of travel.
#include <cstdint>

#include "common/vec2.h"

namespace copo::sim {

// kSide: a continuous white line at a road's edge with a sidewalk beyond it (MetaDrive's SIDE;
// sim/sidewalks.h). Road network version 1 draws road edges as kContinuousWhite.
enum class LineType : uint8_t { kNone, kBroken, kContinuousWhite, kContinuousYellow, kSide };

inline bool is_continuous(LineType t) {
  return t == LineType::kContinuousWhite || t == LineType::kContinuousYellow ||
         t == LineType::kSide;
}

struct LaneCoord {
  double s = 0.0;
  double l = 0.0;
};

class Lane {
 public:
  static Lane straight(Vec2 start, double heading, double length, double width);
  static Lane straight_between(Vec2 start, Vec2 end, double width);
  // `turn` = +1 for a left (counter-clockwise) arc, -1 for a right (clockwise) arc.
  static Lane arc(Vec2 center, double radius, double start_phase, double sweep, int turn,
                  double width);

  Vec2 position(double s, double l = 0.0) const;
  // Local coordinates of a world point. Beyond the ends, s extends the lane's own geometry
  // (a straight line or the same circle), so s < 0 or s > length() means "not on this lane".
  LaneCoord local(Vec2 p) const;
  double heading_at(double s) const;
  // True when p lies on the lane surface: 0 <= s <= length and |l| <= width / 2.
  bool contains(Vec2 p) const;
  // A micrometre of slack along s so that the exact joint between two lanes belongs to both.
  bool contains(LaneCoord c) const {
    return c.s >= -1e-6 && c.s <= length_ + 1e-6 && c.l >= -0.5 * width_ && c.l <= 0.5 * width_;
  }

  double length() const { return length_; }
  double width() const { return width_; }
  bool is_arc() const { return is_arc_; }
  double radius() const { return radius_; }
  Vec2 center() const { return center_; }
  // +1 for counter-clockwise (left) arcs, -1 for clockwise (right), 0 for straight lanes.
  int turn() const { return turn_; }
  double sweep() const { return sweep_; }  // unsigned arc angle, radians; 0 when straight
  Vec2 start() const { return position(0.0); }
  Vec2 end() const { return position(length_); }

  LineType left_line = LineType::kNone;
  LineType right_line = LineType::kNone;

 private:
  bool is_arc_ = false;
  int turn_ = 0;
  double length_ = 0.0;
  double width_ = 3.5;
  // straight
  Vec2 start_;
  Vec2 dir_;
  // arc
  Vec2 center_;
  double radius_ = 0.0;
  double start_phase_ = 0.0;
  double sweep_ = 0.0;
};

}  // namespace copo::sim
