#include "sim/lidar.h"

#include <gtest/gtest.h>

#include "common/random.h"
#include "test_util.h"

namespace copo::sim {
namespace {

std::vector<VehicleView> as_views(const std::vector<Obstacle>& obs) {
  std::vector<VehicleView> v;
  for (size_t i = 0; i < obs.size(); ++i) {
    const Obstacle& o = obs[i];
    v.push_back({static_cast<AgentId>(i), o.x, o.y, std::atan2(o.sin_h, o.cos_h), 2 * o.half_length,
                 2 * o.half_width, 0.0, false, Termination::kNone});
  }
  return v;
}

TEST(Lidar, HandPlacedVehicles) {
  const Lidar lidar(72, 40.0);
  // Ego at the origin facing +x; one car 10 m ahead (rear bumper at 10 - 2.255), one 6 m to
  // the right side-on, one 50 m behind (out of range).
  std::vector<Obstacle> obs = {
      Obstacle::box(0, 0, 0, 4.51, 1.852), Obstacle::box(10, 0, 0, 4.51, 1.852),
      Obstacle::box(0, -6, kPi / 2, 4.51, 1.852), Obstacle::box(-50, 0, 0, 4.51, 1.852)};
  std::vector<float> out(72);
  lidar.scan(0, 0, 0, obs, 0, out.data());
  EXPECT_NEAR(out[0] * 40.0, 10 - 2.255, 1e-5);  // straight ahead
  EXPECT_NEAR(out[18] * 40.0, 6 - 2.255, 1e-5);  // ray 18 = 90 degrees clockwise = right
  EXPECT_FLOAT_EQ(out[36], 1.0f);                // behind: the far car is out of range
  EXPECT_FLOAT_EQ(out[54], 1.0f);                // left: nothing
}

// The interval-pruned scan equals an edge-by-edge brute force on random scenes.
TEST(Lidar, MatchesBruteForceReference) {
  Rng rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const int rays = trial % 3 == 0 ? 240 : 72;
    const double range = trial % 2 ? 20.0 : 40.0;
    const Lidar lidar(rays, range);
    std::vector<Obstacle> obs;
    const int n = 1 + static_cast<int>(rng.uniform_int(40));
    for (int k = 0; k < n; ++k)
      obs.push_back(Obstacle::box(rng.uniform(-45, 45), rng.uniform(-45, 45),
                                  rng.uniform(-kPi, kPi), rng.uniform(1, 10), rng.uniform(1, 4)));
    const int ego = static_cast<int>(rng.uniform_int(n));
    const double heading = rng.uniform(-kPi, kPi);
    std::vector<float> out(rays);
    lidar.scan(obs[ego].x, obs[ego].y, heading, obs, ego, out.data());
    const auto ref =
        test::brute_force_lidar({obs[ego].x, obs[ego].y}, heading, rays, range, as_views(obs), ego,
                                /*every_height=*/true);
    for (int i = 0; i < rays; ++i)
      ASSERT_NEAR(out[i], ref[i], 1e-5) << "trial " << trial << " ray " << i;
  }
}

TEST(Lidar, OriginInsideAnObstacleReadsZero) {
  const Lidar lidar(72, 40.0);
  std::vector<Obstacle> obs = {Obstacle::box(0.5, 0.2, 0.3, 4.51, 1.852)};
  std::vector<float> out(72);
  lidar.scan(0, 0, 1.0, obs, -1, out.data());
  for (float v : out) EXPECT_FLOAT_EQ(v, 0.0f);
}

}  // namespace
}  // namespace copo::sim
