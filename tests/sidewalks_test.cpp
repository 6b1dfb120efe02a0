// The sidewalk bodies beyond kSide lines: where they are, and the footprint test against a
// brute-force sampling of the car's rectangle.
#include "sim/sidewalks.h"

#include <gtest/gtest.h>

#include "common/random.h"
#include "sim/scene_catalog.h"

namespace copo::sim {
namespace {

// One eastbound lane along y = 0 from x = 0 to 30, its right edge (y = -1.75) a kSide line.
RoadNetwork straight_road() {
  RoadNetwork net("test");
  Road r;
  r.name = "east";
  r.lanes = {Lane::straight_between({0, 0}, {30, 0}, 3.5)};
  set_lines(r.lanes, LineType::kContinuousYellow, LineType::kNone, LineType::kSide);
  net.add_road(std::move(r));
  net.finalize();
  return net;
}

TEST(Sidewalks, BodiesStartSixtyCentimetresBeyondTheLine) {
  const RoadNetwork net = straight_road();
  const Sidewalks s(net);
  EXPECT_EQ(s.num_bodies(), 10);  // 30 m in 3 m pieces
  // A car heading east whose right side is 0.55 m beyond the line does not touch; 0.65 m does.
  const double hl = 2.255, hw = 0.926, line = -1.75;
  EXPECT_FALSE(s.touches(15.0, line - 0.55 + hw, 0.0, hl, hw));
  EXPECT_TRUE(s.touches(15.0, line - 0.65 + hw, 0.0, hl, hw));
  // Nor beyond 3.6 m, where the body ends, nor past the road's end.
  EXPECT_FALSE(s.touches(15.0, line - 3.7 - hw, 0.0, hl, hw));
  EXPECT_FALSE(s.touches(40.0, line - 2.0, 0.0, hl, hw));
  // The yellow line on the left has none.
  EXPECT_FALSE(s.touches(15.0, 1.75 + 1.0, 0.0, hl, hw));
}

// The separating-axis test against sampling the car's rectangle densely.
TEST(Sidewalks, FootprintTestMatchesSampling) {
  const auto net = scene_spec("roundabout", 2).network;
  const Sidewalks s(*net);
  ASSERT_GT(s.num_bodies(), 100);
  const Bounds b = net->bounds();
  Rng rng(5);
  const double hl = 2.255, hw = 0.926;
  int hits = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double x = rng.uniform(b.min_x, b.max_x), y = rng.uniform(b.min_y, b.max_y);
    const double h = rng.uniform(-kPi, kPi);
    bool sampled = false;
    const Vec2 u = unit_vector(h), n = u.left_normal();
    for (int i = 0; i <= 40 && !sampled; ++i) {
      for (int j = 0; j <= 16 && !sampled; ++j) {
        const Vec2 p = Vec2{x, y} + u * (hl * (2.0 * i / 40 - 1)) + n * (hw * (2.0 * j / 16 - 1));
        for (const Sidewalks::Box& box : s.boxes()) {
          const Vec2 d = p - box.centre;
          if (std::abs(d.dot(box.axis)) <= box.half_length &&
              std::abs(d.dot(box.axis.left_normal())) <= box.half_width) {
            sampled = true;
            break;
          }
        }
      }
    }
    const bool exact = s.touches(x, y, h, hl, hw);
    // Sampling may miss a graze of less than its spacing (0.12 m); it never finds a false one.
    if (sampled) EXPECT_TRUE(exact) << "trial " << trial;
    hits += exact;
  }
  EXPECT_GT(hits, 100);
}

}  // namespace
}  // namespace copo::sim
