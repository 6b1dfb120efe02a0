// Tollgate: 3 lanes per direction. Along x: entry 0-70 (3 lanes), widening 70-105 (3 -> 8),
// straight 105-107, toll block 107-117 (8 lanes, every line continuous, 3 km/h limit),
// narrowing 117-152 (8 -> 3), exit 152-222. Booths (10 x 3.5 x 5 m) stand at x = 112 on lanes
// 1, 3, 5, 7 of both directions; lanes 0, 2, 4, 6 are the gates.
#include "sim/scene_catalog.h"

namespace copo::sim {
namespace {

constexpr double kLength = 222.0;

}  // namespace

std::shared_ptr<const RoadNetwork> build_tollgate() {
  auto net = std::make_shared<RoadNetwork>("tollgate");
  const auto Y = LineType::kContinuousYellow;
  const auto W = LineType::kContinuousWhite;
  const auto B = LineType::kBroken;
  const std::vector<double> three{0, 1, 2}, eight{0, 1, 2, 3, 4, 5, 6, 7};
  const std::vector<double> fanned{0, 1, 2, 2, 2, 2, 2, 2};  // lanes 3-7 open out of lane 2
  // Both directions share the sections in x (the booths stand at x = 112 for both), so the
  // opposite direction meets them in reverse: it widens over 152-117 and narrows over 105-70.
  {
    CorridorBuilder c(*net, +1, "east_");
    const int entry = c.section("entry", 0, 70, three, three, Y, B, W);
    c.section("widen", 70, 105, fanned, eight, Y, B, W);
    c.section("approach", 105, 107, eight, eight, Y, B, W);
    const int block = c.section("toll_block", 107, 117, eight, eight, Y, W, W);
    c.section("narrow", 117, 152, eight, fanned, Y, B, W);
    const int exit = c.section("exit", 152, kLength, three, three, Y, B, W);
    net->mutable_road(entry).spawn = true;
    net->mutable_road(exit).destination = true;
    net->mutable_road(block).toll_block = true;
  }
  {
    CorridorBuilder c(*net, -1, "west_");
    const int entry = c.section("entry", kLength, 152, three, three, Y, B, W);
    c.section("widen", 152, 117, fanned, eight, Y, B, W);
    const int block = c.section("toll_block", 117, 107, eight, eight, Y, W, W);
    c.section("approach", 107, 105, eight, eight, Y, B, W);
    c.section("narrow", 105, 70, eight, fanned, Y, B, W);
    const int exit = c.section("exit", 70, 0, three, three, Y, B, W);
    net->mutable_road(entry).spawn = true;
    net->mutable_road(exit).destination = true;
    net->mutable_road(block).toll_block = true;
  }
  net->finalize();
  return net;
}

std::vector<StaticBox> tollgate_booths(const RoadNetwork& net) {
  std::vector<StaticBox> booths;
  for (const Road& r : net.roads()) {
    if (!r.toll_block) continue;
    for (int k : {1, 3, 5, 7}) {
      const Lane& lane = r.lanes[k];
      const Vec2 c = lane.position(0.5 * lane.length());
      booths.push_back({c.x, c.y, lane.heading_at(0.0), 10.0, kLaneWidth, 5.0});
    }
  }
  return booths;
}

}  // namespace copo::sim
