#include "sim/lane.h"

#include <gtest/gtest.h>

#include "common/random.h"

namespace copo::sim {
namespace {

TEST(Lane, StraightRoundTrip) {
  const Lane lane = Lane::straight({3.0, -2.0}, 0.7, 50.0, 3.5);
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) {
    const double s = rng.uniform(-10, 60), l = rng.uniform(-5, 5);
    const LaneCoord c = lane.local(lane.position(s, l));
    EXPECT_NEAR(c.s, s, 1e-9);
    EXPECT_NEAR(c.l, l, 1e-9);
  }
  EXPECT_NEAR(lane.end().x, 3.0 + 50 * std::cos(0.7), 1e-9);
}

// Arcs of both turn directions: (s, l) -> (x, y) -> (s, l) is the identity within the arc and a
// little beyond its ends, and l > 0 is always to the left of the direction of travel.
class ArcLaneTest : public ::testing::TestWithParam<int> {};

TEST_P(ArcLaneTest, RoundTripAndOrientation) {
  const int turn = GetParam();
  const double radius = 13.5, sweep = 70 * kDegToRad;
  const Lane lane = Lane::arc({60.0, -17.0}, radius, 0.5 * kPi, sweep, turn, 3.5);
  EXPECT_NEAR(lane.length(), radius * sweep, 1e-12);
  Rng rng(2 + turn);
  for (int i = 0; i < 2000; ++i) {
    const double s = rng.uniform(-3.0, lane.length() + 3.0), l = rng.uniform(-1.75, 1.75);
    const Vec2 p = lane.position(s, l);
    const LaneCoord c = lane.local(p);
    EXPECT_NEAR(c.s, s, 1e-9) << "s=" << s << " l=" << l;
    EXPECT_NEAR(c.l, l, 1e-9) << "s=" << s << " l=" << l;
    // Orientation: the offset point is on the left of the heading when l > 0.
    const Vec2 centre_line = lane.position(s, 0.0);
    const Vec2 fwd = unit_vector(lane.heading_at(s));
    EXPECT_NEAR(fwd.cross(p - centre_line), l, 1e-9);
  }
}

TEST_P(ArcLaneTest, HeadingMatchesFiniteDifference) {
  const int turn = GetParam();
  const Lane lane = Lane::arc({0.0, 0.0}, 20.0, 1.0, 90 * kDegToRad, turn, 3.5);
  for (double s = 0.5; s < lane.length() - 0.5; s += 1.0) {
    const Vec2 d = lane.position(s + 1e-6) - lane.position(s - 1e-6);
    EXPECT_NEAR(wrap_angle(std::atan2(d.y, d.x) - lane.heading_at(s)), 0.0, 1e-6);
  }
  // Curvature sign: a left arc turns counter-clockwise.
  const double dh = wrap_angle(lane.heading_at(lane.length()) - lane.heading_at(0));
  EXPECT_NEAR(dh, turn * 90 * kDegToRad, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(BothTurns, ArcLaneTest, ::testing::Values(+1, -1));

TEST(Lane, ContainsOnlyTheLaneSurface) {
  const Lane lane = Lane::arc({0, 0}, 30.0, 0.0, 0.5 * kPi, +1, 3.5);
  EXPECT_TRUE(lane.contains(lane.position(5.0, 1.7)));
  EXPECT_FALSE(lane.contains(lane.position(5.0, 1.8)));
  EXPECT_FALSE(lane.contains(lane.position(-0.5, 0.0)));
  EXPECT_FALSE(lane.contains(lane.position(lane.length() + 0.5, 0.0)));
  EXPECT_FALSE(lane.contains(Vec2{-30.0, 0.0}));  // opposite side of the circle
}

}  // namespace
}  // namespace copo::sim
