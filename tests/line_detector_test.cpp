// The side and lane-line detectors against a brute-force reference over every painted line.
#include "sim/line_detector.h"

#include <gtest/gtest.h>

#include "common/random.h"
#include "sim/scene_catalog.h"

namespace copo::sim {
namespace {

struct Segment {
  Vec2 a, b;
};

// Every line of a network of straight lanes as one exact segment (no chords, no grid).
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

class LineDetectorTest : public ::testing::TestWithParam<std::tuple<std::string, bool>> {};

TEST_P(LineDetectorTest, MatchesBruteForce) {
  const auto [scene, continuous_only] = GetParam();
  const auto net = scene_spec(scene).network;
  const LineDetector detector(*net, continuous_only);
  const auto segments = painted_lines(*net, continuous_only);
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
                                            ::testing::Bool()));

}  // namespace
}  // namespace copo::sim
