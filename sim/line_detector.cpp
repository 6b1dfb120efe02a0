#include "sim/line_detector.h"

#include <algorithm>
#include <cmath>

#include "sim/fast_math.h"

namespace copo::sim {
namespace {

// MetaDrive 0.2.5's line bodies (DrivableAreaProperty): a box LANE_LINE_WIDTH / 2 wide per chord
// of LANE_SEGMENT_LENGTH along a continuous line, and per STRIPE_LENGTH dash of a broken one.
constexpr double kChordLength = 4.0;
constexpr double kStripeLength = 1.5;
constexpr double kBodyHalfWidth = 0.15 / 4;

void add_boundary(const Lane& lane, double l, std::vector<Vec2>& pts) {
  pts.clear();
  // Arcs become chords of at most 1 m (sagitta below 1 cm for radii above 12 m).
  const int n = lane.is_arc() ? std::max(2, static_cast<int>(std::ceil(lane.length())) + 1) : 2;
  for (int i = 0; i < n; ++i) pts.push_back(lane.position(lane.length() * i / (n - 1), l));
}

// The stretches [s0, s1] of a lane's line that carry a body, for a piece [a, b] of the lane
// (MetaDrive builds some of our roads as two: Road::line_split).
void add_pieces(bool broken, double a, double b, std::vector<std::pair<double, double>>& out) {
  const double length = b - a;
  if (broken) {
    // construct_broken_line: int(L / 3) dashes at 3 k, the last one ending 1.5 m before the end.
    const int n = static_cast<int>(length / (2.0 * kStripeLength));
    for (int k = 0; k < n; ++k) {
      const double s0 = a + 2.0 * kStripeLength * k;
      const double s1 = k + 1 == n ? b - kStripeLength : s0 + kStripeLength;
      out.push_back({s0, s1});
    }
  } else {
    // construct_continuous_line: int(L / 4) chords (one when shorter), the last to the end.
    const int n = std::max(1, static_cast<int>(length / kChordLength));
    for (int k = 0; k < n; ++k)
      out.push_back({a + kChordLength * k, k + 1 == n ? b : a + kChordLength * (k + 1)});
  }
}

}  // namespace

LineDetector::LineDetector(const RoadNetwork& net, bool continuous_only, bool line_bodies) {
  std::vector<Vec2> pts;
  std::vector<std::pair<double, double>> pieces;
  auto wanted = [&](LineType t) {
    return t != LineType::kNone && (!continuous_only || is_continuous(t));
  };
  auto add_bodies = [&](const Road& r, const Lane& lane, LineType t, double l) {
    pieces.clear();
    const bool broken = !is_continuous(t);
    if (r.line_split > 0.0 && r.line_split < lane.length()) {
      add_pieces(broken, 0.0, r.line_split, pieces);
      add_pieces(broken, r.line_split, lane.length(), pieces);
    } else {
      add_pieces(broken, 0.0, lane.length(), pieces);
    }
    for (const auto& [s0, s1] : pieces) {
      const Vec2 p0 = lane.position(s0, l), p1 = lane.position(s1, l);
      const double len = (p1 - p0).norm();
      if (len <= 0.0) continue;  // MetaDrive skips an empty body
      const Vec2 u = (p1 - p0) * (1.0 / len), n = u.left_normal() * kBodyHalfWidth;
      const Vec2 c[4] = {p0 + n, p1 + n, p1 - n, p0 - n};
      for (int k = 0; k < 4; ++k) segments_.push_back({c[k], c[(k + 1) % 4]});
    }
  };
  for (const Road& r : net.roads()) {
    for (size_t i = 0; i < r.lanes.size(); ++i) {
      const Lane& lane = r.lanes[i];
      const double half = 0.5 * lane.width();
      for (const auto& [t, l] : {std::pair{lane.left_line, half}, {lane.right_line, -half}}) {
        if (!wanted(t) || (l > 0 && i != 0)) continue;  // a left line only on lane 0
        if (line_bodies) {
          add_bodies(r, lane, t, l);
          continue;
        }
        add_boundary(lane, l, pts);
        for (size_t k = 0; k + 1 < pts.size(); ++k) segments_.push_back({pts[k], pts[k + 1]});
      }
    }
  }
  const Bounds b = net.bounds();
  min_x_ = b.min_x - 1.0;
  min_y_ = b.min_y - 1.0;
  nx_ = static_cast<int>(std::ceil((b.max_x + 1.0 - min_x_) / cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((b.max_y + 1.0 - min_y_) / cell_)) + 1;
  cells_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (int k = 0; k < static_cast<int>(segments_.size()); ++k) {
    const Segment& s = segments_[k];
    const int x0 =
        std::clamp(static_cast<int>((std::min(s.a.x, s.b.x) - min_x_) / cell_), 0, nx_ - 1);
    const int x1 =
        std::clamp(static_cast<int>((std::max(s.a.x, s.b.x) - min_x_) / cell_), 0, nx_ - 1);
    const int y0 =
        std::clamp(static_cast<int>((std::min(s.a.y, s.b.y) - min_y_) / cell_), 0, ny_ - 1);
    const int y1 =
        std::clamp(static_cast<int>((std::max(s.a.y, s.b.y) - min_y_) / cell_), 0, ny_ - 1);
    for (int cx = x0; cx <= x1; ++cx)
      for (int cy = y0; cy <= y1; ++cy) cells_[cy * nx_ + cx].push_back(k);
  }
  stamp_.assign(segments_.size(), -1);
}

void LineDetector::scan(double x, double y, double heading, int n, double range, float* out) const {
  std::fill(out, out + n, 1.0f);
  ++query_;
  const double step = 2.0 * kPi / n;
  if (table_rays_ != n) {
    table_rays_ = n;
    cos_i_.resize(n);
    sin_i_.resize(n);
    for (int i = 0; i < n; ++i) {
      cos_i_[i] = std::cos(i * step);
      sin_i_[i] = std::sin(i * step);
    }
  }
  const double ch = std::cos(heading), sh = std::sin(heading);
  const Vec2 o{x, y};
  const int x0 = std::clamp(static_cast<int>((x - range - min_x_) / cell_), 0, nx_ - 1);
  const int x1 = std::clamp(static_cast<int>((x + range - min_x_) / cell_), 0, nx_ - 1);
  const int y0 = std::clamp(static_cast<int>((y - range - min_y_) / cell_), 0, ny_ - 1);
  const int y1 = std::clamp(static_cast<int>((y + range - min_y_) / cell_), 0, ny_ - 1);
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      for (int k : cells_[cy * nx_ + cx]) {
        if (stamp_[k] == query_) continue;
        stamp_[k] = query_;
        const Segment& s = segments_[k];
        const Vec2 a = s.a - o, b = s.b - o;
        // Rays between the bearings of the two endpoints (the short way round) can hit it.
        // Bearings relative to the heading (fast_atan2 errs by < 1e-5 rad; the margin covers it).
        const double ba = fast_atan2(a.y * ch - a.x * sh, a.x * ch + a.y * sh);
        const double delta = wrap_angle(fast_atan2(b.y * ch - b.x * sh, b.x * ch + b.y * sh) - ba);
        const double lo = ba + std::min(0.0, delta) - 1e-4, hi = ba + std::max(0.0, delta) + 1e-4;
        const int j0 = static_cast<int>(std::ceil(-hi / step));
        int j1 = static_cast<int>(std::floor(-lo / step));
        if (j1 - j0 >= n) j1 = j0 + n - 1;
        const Vec2 e = b - a;
        for (int j = j0; j <= j1; ++j) {
          const int i = ((j % n) + n) % n;
          // Ray i: the heading turned clockwise by i steps.
          const Vec2 d{ch * cos_i_[i] + sh * sin_i_[i], sh * cos_i_[i] - ch * sin_i_[i]};
          const double den = d.cross(e);
          if (std::abs(den) < 1e-12) continue;
          const double t = a.cross(e) / den;
          const double u = a.cross(d) / den;
          if (t < 0.0 || t > range || u < 0.0 || u > 1.0) continue;
          out[i] = std::min(out[i], static_cast<float>(t / range));
        }
      }
    }
  }
}

}  // namespace copo::sim
