// The side and lane-line detectors against a brute-force reference over every painted line.
#include "sim/line_detector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/random.h"
#include "sim/scene_catalog.h"
#include "sim/scene_config.h"

namespace copo::sim {
namespace {

struct Segment {
  Vec2 a, b;
};

// Every line of a network of straight lanes as one exact segment (no chords, no grid): what the
// detector sees without line bodies.
std::vector<Segment> painted_lines(const RoadNetwork& net, bool continuous_only) {
  std::vector<Segment> out;
  auto wanted = [&](LineType t) {
    return t != LineType::kNone && (!continuous_only || is_continuous(t));
  };
  for (const Road& r : net.roads()) {
    for (size_t i = 0; i < r.lanes.size(); ++i) {
      const Lane& lane = r.lanes[i];
      EXPECT_FALSE(lane.is_arc());
      const double h = 0.5 * lane.width();
      if (i == 0 && wanted(lane.left_line))
        out.push_back({lane.position(0, h), lane.position(lane.length(), h)});
      if (wanted(lane.right_line))
        out.push_back({lane.position(0, -h), lane.position(lane.length(), -h)});
    }
  }
  return out;
}

// MetaDrive's line bodies, built here from its rule as written (abs_lane.py), stretch by
// stretch: along a continuous line a box per 4 m from the lane's start (the last one to its end,
// one box when shorter), along a broken line a 1.5 m box at every 3 m (int(L / 3) of them, the
// last ending 1.5 m before the end); 0.075 m wide. A road with line_split is two such lanes.
std::vector<Segment> line_bodies(const RoadNetwork& net, bool continuous_only) {
  std::vector<Segment> out;
  auto box = [&](const Lane& lane, double s0, double s1, double l) {
    const Vec2 a = lane.position(s0, l), b = lane.position(s1, l);
    const Vec2 n = (b - a).left_normal() * (0.0375 / (b - a).norm());
    out.push_back({a + n, b + n});
    out.push_back({b + n, b - n});
    out.push_back({b - n, a - n});
    out.push_back({a - n, a + n});
  };
  auto stretch = [&](const Lane& lane, bool broken, double from, double to, double l) {
    const double length = to - from;
    if (broken) {
      const int count = static_cast<int>(std::floor(length / 3.0));
      for (int k = 0; k < count; ++k)
        box(lane, from + 3.0 * k, k == count - 1 ? to - 1.5 : from + 3.0 * k + 1.5, l);
      return;
    }
    int count = static_cast<int>(std::floor(length / 4.0));
    if (count == 0) count = 1;
    for (int k = 0; k < count; ++k)
      box(lane, from + 4.0 * k, k == count - 1 ? to : from + 4.0 * (k + 1), l);
  };
  for (const Road& r : net.roads()) {
    for (size_t i = 0; i < r.lanes.size(); ++i) {
      const Lane& lane = r.lanes[i];
      const double h = 0.5 * lane.width();
      for (auto [t, l] : {std::pair{lane.left_line, h}, std::pair{lane.right_line, -h}}) {
        if (t == LineType::kNone || (continuous_only && !is_continuous(t))) continue;
        if (l > 0 && i != 0) continue;  // a lane's left line is its left neighbour's right one
        const bool broken = !is_continuous(t);
        if (r.line_split > 0) {
          stretch(lane, broken, 0.0, r.line_split, l);
          stretch(lane, broken, r.line_split, lane.length(), l);
        } else {
          stretch(lane, broken, 0.0, lane.length(), l);
        }
      }
    }
  }
  return out;
}

double brute_force_ray(Vec2 o, Vec2 d, const std::vector<Segment>& segments, double range) {
  double best = 1.0;
  for (const Segment& s : segments) {
    const Vec2 e = s.b - s.a, w = s.a - o;
    const double den = d.cross(e);
    if (std::abs(den) < 1e-12) continue;
    const double t = w.cross(e) / den, u = w.cross(d) / den;
    if (t >= 0 && t <= range && u >= 0 && u <= 1) best = std::min(best, t / range);
  }
  return best;
}

class LineDetectorTest : public ::testing::TestWithParam<std::tuple<std::string, bool, bool>> {};

TEST_P(LineDetectorTest, MatchesBruteForce) {
  const auto [scene, continuous_only, bodies] = GetParam();
  // With line bodies, the latest network (MetaDrive's, with arcs); without, the first one,
  // all straight, that old checkpoints use.
  const auto net = scene_spec(scene, bodies ? kLatestRoadNetwork : 1).network;
  const LineDetector detector(*net, continuous_only, bodies);
  const auto segments =
      bodies ? line_bodies(*net, continuous_only) : painted_lines(*net, continuous_only);
  const Bounds b = net->bounds();
  Rng rng(13);
  for (int trial = 0; trial < 300; ++trial) {
    const double x = rng.uniform(b.min_x, b.max_x), y = rng.uniform(b.min_y, b.max_y);
    const double heading = rng.uniform(-kPi, kPi);
    const int rays = trial % 2 ? 72 : 4;
    const double range = trial % 3 ? 20.0 : 50.0;
    std::vector<float> out(rays);
    detector.scan(x, y, heading, rays, range, out.data());
    for (int i = 0; i < rays; ++i) {
      const double ref =
          brute_force_ray({x, y}, unit_vector(heading - i * 2 * kPi / rays), segments, range);
      ASSERT_NEAR(out[i], ref, 1e-5) << scene << " trial " << trial << " ray " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(StraightScenes, LineDetectorTest,
                         ::testing::Combine(::testing::Values("tollgate", "bottleneck"),
                                            ::testing::Bool(), ::testing::Bool()));

}  // namespace
}  // namespace copo::sim
