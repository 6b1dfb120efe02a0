#include <gtest/gtest.h>

#include <functional>

#include "sim/scene_catalog.h"
#include "test_util.h"

namespace copo::sim {
namespace {

class NetworkTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::shared_ptr<const RoadNetwork> net = scene_spec(GetParam()).network;
};

// Lane i of a road ends exactly where lane i of each successor starts, with the same heading.
TEST_P(NetworkTest, ConnectionsAreContinuous) {
  int joints = 0;
  for (const Road& r : net->roads()) {
    for (int next : r.next) {
      const Road& n = net->road(next);
      for (size_t i = 0; i < r.lanes.size(); ++i) {
        const Lane& a = r.lanes[i];
        const Lane& b =
            n.lanes[successor_lane(static_cast<int>(i), static_cast<int>(n.lanes.size()))];
        EXPECT_LT((a.end() - b.start()).norm(), 1e-6)
            << r.name << " -> " << n.name << " lane " << i;
        EXPECT_NEAR(wrap_angle(a.heading_at(a.length()) - b.heading_at(0)), 0.0, 1e-9)
            << r.name << " -> " << n.name;
        ++joints;
      }
    }
  }
  EXPECT_GT(joints, 10);
  // No dangling lane: every lane of a road with predecessors starts where one of them ends.
  for (const Road& r : net->roads()) {
    if (r.prev.empty()) continue;
    for (const Lane& lane : r.lanes) {
      bool fed = false;
      for (int p : r.prev)
        for (const Lane& pl : net->road(p).lanes) fed |= (pl.end() - lane.start()).norm() < 1e-6;
      EXPECT_TRUE(fed) << "a lane of " << r.name << " starts where no lane ends";
    }
  }
}

TEST_P(NetworkTest, LanesAreParallelAtLaneWidth) {
  for (const Road& r : net->roads()) {
    if (r.fan) continue;  // widening / narrowing roads converge by design
    for (size_t i = 1; i < r.lanes.size(); ++i) {
      for (double f : {0.0, 0.5, 1.0}) {
        const Lane& a = r.lanes[0];
        const Vec2 p = r.lanes[i].position(f * r.lanes[i].length());
        const LaneCoord c = a.local(p);
        EXPECT_NEAR(c.l, -kLaneWidth * static_cast<double>(i), 1e-9) << r.name;
      }
    }
  }
}

TEST_P(NetworkTest, SpawnCapacityAndSlots) {
  // 4 arms x 2 lanes x 6 slots (s = 4, 12, ..., 44 on the 50 usable metres of a 60 m arm);
  // the west arm's start 10 m in, where MetaDrive's spawn road begins after its lead-in road.
  EXPECT_EQ(net->spawn_capacity(), 48);
  int shifted = 0;
  for (const SpawnSlot& slot : net->spawn_slots()) {
    const Road& road = net->road(slot.road);
    EXPECT_DOUBLE_EQ(slot.s, road.spawn_from + 4.0 + 8.0 * slot.index);
    EXPECT_LE(slot.s - road.spawn_from + 4.0, road.lanes[slot.lane].length() - 10.0 + 1e-9);
    EXPECT_LE(slot.s + 4.0, road.lanes[slot.lane].length() + 1e-9);
    shifted += road.spawn_from > 0;
  }
  EXPECT_EQ(shifted, 12);  // the west arm's 2 lanes x 6
  // Old checkpoints' slots (spawn_slots_from_road_start): from each road's start.
  for (const SpawnSlot& slot : net->spawn_slots(true))
    EXPECT_DOUBLE_EQ(slot.s, 4.0 + 8.0 * slot.index);
  EXPECT_EQ(net->spawn_roads().size(), 4u);
  EXPECT_EQ(net->destination_roads().size(), 4u);
}

// Every spawn road reaches every destination, and no route with fewer roads exists
// (checked by an exhaustive depth-limited search).
TEST_P(NetworkTest, RoutesAreValidAndShortest) {
  for (int from : net->spawn_roads()) {
    for (int to : net->destination_roads()) {
      const std::vector<int>& route = net->route(from, to);
      ASSERT_FALSE(route.empty()) << net->road(from).name << " -> " << net->road(to).name;
      EXPECT_EQ(route.front(), from);
      EXPECT_EQ(route.back(), to);
      for (size_t k = 0; k + 1 < route.size(); ++k) {
        const auto& nx = net->road(route[k]).next;
        EXPECT_NE(std::find(nx.begin(), nx.end(), route[k + 1]), nx.end());
      }
      std::function<bool(int, int)> reach = [&](int road, int depth) {
        if (road == to) return true;
        if (depth == 0) return false;
        for (int n : net->road(road).next)
          if (reach(n, depth - 1)) return true;
        return false;
      };
      EXPECT_FALSE(reach(from, static_cast<int>(route.size()) - 2))
          << "a shorter route exists from " << net->road(from).name << " to " << net->road(to).name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, NetworkTest, ::testing::Values("roundabout", "intersection"));

TEST(Roundabout, GeometryMatchesSpec) {
  auto net = scene_spec("roundabout").network;
  // The ring's centre: the entry arcs of opposite arms are symmetric about (105.43, -1.75).
  const Road& west_entry = net->road(test::find_road(*net, "west_entry"));
  const Road& east_entry = net->road(test::find_road(*net, "east_entry"));
  const Vec2 mid = (west_entry.lanes[0].end() + east_entry.lanes[0].end()) * 0.5;
  EXPECT_NEAR(mid.x, 105.43, 0.01);
  EXPECT_NEAR(mid.y, -1.75, 0.01);
  // Radii and sweeps of the spec, lane 0 / lane 1.
  const Road& ring_a = net->road(test::find_road(*net, "west_ring_a"));
  EXPECT_NEAR(ring_a.lanes[0].radius(), 37.0, 1e-9);
  EXPECT_NEAR(ring_a.lanes[1].radius(), 40.5, 1e-9);
  EXPECT_NEAR(ring_a.lanes[0].sweep(), 50 * kDegToRad, 1e-9);
  EXPECT_EQ(ring_a.lanes[0].turn(), +1);
  EXPECT_NEAR(west_entry.lanes[0].radius(), 13.5, 1e-9);
  EXPECT_NEAR(west_entry.lanes[1].radius(), 10.0, 1e-9);
  EXPECT_EQ(west_entry.lanes[0].turn(), -1);
  const Road& ring_b = net->road(test::find_road(*net, "west_ring_b"));
  EXPECT_NEAR(ring_b.lanes[0].radius(), 31.09, 1e-9);
  EXPECT_NEAR(ring_b.lanes[1].radius(), 34.59, 1e-9);
  // The west arm's inbound lane 0 runs along +x from x = 0 beside the centre line y = -1.75.
  const Road& west_in = net->road(test::find_road(*net, "west_in"));
  EXPECT_NEAR(west_in.lanes[0].start().x, 0.0, 1e-9);
  EXPECT_NEAR(west_in.lanes[0].start().y, -3.5, 1e-9);
  EXPECT_NEAR(west_in.lanes[0].length(), 60.0, 1e-9);
  // The west exit ends on the south arm's outbound lane 0 at x = 105.43 - 1.75.
  const Road& west_exit = net->road(test::find_road(*net, "west_exit"));
  EXPECT_NEAR(west_exit.lanes[0].end().x, 105.43 - 1.75, 0.01);
}

TEST(Intersection, GeometryMatchesSpec) {
  auto net = scene_spec("intersection").network;
  const Road& right = net->road(test::find_road(*net, "west_right"));
  const Road& left = net->road(test::find_road(*net, "west_left"));
  const Road& uturn = net->road(test::find_road(*net, "west_uturn"));
  const Road& straight = net->road(test::find_road(*net, "west_straight"));
  EXPECT_NEAR(right.lanes[0].radius(), 13.5, 1e-9);
  EXPECT_NEAR(right.lanes[1].radius(), 10.0, 1e-9);
  EXPECT_NEAR(left.lanes[0].radius(), 17.0, 1e-9);
  EXPECT_NEAR(left.lanes[1].radius(), 20.5, 1e-9);
  EXPECT_NEAR(uturn.lanes[0].radius(), 1.75, 1e-9);
  EXPECT_NEAR(uturn.lanes[1].radius(), 5.25, 1e-9);
  EXPECT_NEAR(uturn.lanes[0].sweep(), kPi, 1e-9);
  EXPECT_NEAR(straight.lanes[0].length(), 30.5, 1e-9);
  // Right turn from the west arm lands on the south arm's outbound lanes.
  const Road& south_out = net->road(test::find_road(*net, "south_out"));
  EXPECT_LT((right.lanes[0].end() - south_out.lanes[0].start()).norm(), 1e-9);
  EXPECT_LT((right.lanes[1].end() - south_out.lanes[1].start()).norm(), 1e-9);
}

}  // namespace
}  // namespace copo::sim
