#include "sim/sidewalks.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace copo::sim {
namespace {

constexpr double kSegment = 3.0;   // SIDEWALK_LENGTH
constexpr double kWidth = 3.0;     // SIDEWALK_WIDTH
constexpr double kLineDist = 0.6;  // SIDEWALK_LINE_DIST

// Separating-axis test of two rectangles given by centre, unit axis and half extents.
bool overlap(const Sidewalks::Box& a, const Sidewalks::Box& b) {
  const Vec2 d = b.centre - a.centre;
  const Vec2 axes[4] = {a.axis, a.axis.left_normal(), b.axis, b.axis.left_normal()};
  for (const Vec2& n : axes) {
    const double ra = a.half_length * std::abs(a.axis.dot(n)) +
                      a.half_width * std::abs(a.axis.left_normal().dot(n));
    const double rb = b.half_length * std::abs(b.axis.dot(n)) +
                      b.half_width * std::abs(b.axis.left_normal().dot(n));
    if (std::abs(d.dot(n)) > ra + rb) return false;
  }
  return true;
}

}  // namespace

Sidewalks::Sidewalks(const RoadNetwork& net) {
  for (const Road& r : net.roads()) {
    for (const Lane& lane : r.lanes) {
      if (lane.right_line != LineType::kSide) continue;
      const double edge = -0.5 * lane.width();
      const int n = static_cast<int>(lane.length() / kSegment);
      // Inside of a right turn, outside of a left one (the sidewalk is on the right).
      const double factor =
          !lane.is_arc()    ? 1.0
          : lane.turn() < 0 ? 1.0 - kLineDist / lane.radius()
                            : (1.0 + kWidth / lane.radius()) * (1.0 + kLineDist / lane.radius());
      for (int k = 0; k < n; ++k) {
        const Vec2 a = lane.position(kSegment * k, edge);
        const Vec2 b = lane.position(k + 1 == n ? lane.length() : kSegment * (k + 1), edge);
        const Vec2 d = b - a;
        const double chord = d.norm();
        if (chord < 0.1) continue;  // MetaDrive skips such a piece
        Box box;
        box.axis = d * (1.0 / chord);
        // Beyond the line: to the right of travel.
        box.centre = (a + b) * 0.5 - box.axis.left_normal() * (0.5 * kWidth + kLineDist);
        box.half_length = 0.5 * chord * factor;
        box.half_width = 0.5 * kWidth;
        boxes_.push_back(box);
      }
    }
  }
  if (boxes_.empty()) return;
  double max_x = -std::numeric_limits<double>::infinity(), max_y = max_x;
  min_x_ = min_y_ = std::numeric_limits<double>::infinity();
  auto reach = [](const Box& b) { return b.half_length + b.half_width; };
  for (const Box& b : boxes_) {
    min_x_ = std::min(min_x_, b.centre.x - reach(b));
    min_y_ = std::min(min_y_, b.centre.y - reach(b));
    max_x = std::max(max_x, b.centre.x + reach(b));
    max_y = std::max(max_y, b.centre.y + reach(b));
  }
  nx_ = static_cast<int>(std::ceil((max_x - min_x_) / cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((max_y - min_y_) / cell_)) + 1;
  cells_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (int k = 0; k < static_cast<int>(boxes_.size()); ++k) {
    const Box& b = boxes_[k];
    const int x0 = static_cast<int>((b.centre.x - reach(b) - min_x_) / cell_);
    const int x1 = static_cast<int>((b.centre.x + reach(b) - min_x_) / cell_);
    const int y0 = static_cast<int>((b.centre.y - reach(b) - min_y_) / cell_);
    const int y1 = static_cast<int>((b.centre.y + reach(b) - min_y_) / cell_);
    for (int cx = x0; cx <= x1; ++cx)
      for (int cy = y0; cy <= y1; ++cy) cells_[cy * nx_ + cx].push_back(k);
  }
}

bool Sidewalks::touches(double x, double y, double heading, double half_length,
                        double half_width) const {
  if (boxes_.empty()) return false;
  const Box car{{x, y}, unit_vector(heading), half_length, half_width};
  const double reach = half_length + half_width;
  const int x0 = std::clamp(static_cast<int>((x - reach - min_x_) / cell_), 0, nx_ - 1);
  const int x1 = std::clamp(static_cast<int>((x + reach - min_x_) / cell_), 0, nx_ - 1);
  const int y0 = std::clamp(static_cast<int>((y - reach - min_y_) / cell_), 0, ny_ - 1);
  const int y1 = std::clamp(static_cast<int>((y + reach - min_y_) / cell_), 0, ny_ - 1);
  if (x - reach > min_x_ + nx_ * cell_ || y - reach > min_y_ + ny_ * cell_ || x + reach < min_x_ ||
      y + reach < min_y_)
    return false;
  for (int cy = y0; cy <= y1; ++cy)
    for (int cx = x0; cx <= x1; ++cx)
      for (int k : cells_[cy * nx_ + cx])
        if (overlap(car, boxes_[k])) return true;
  return false;
}

}  // namespace copo::sim
