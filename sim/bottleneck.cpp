// Bottleneck: 4 lanes per direction; entry 0-60, narrowing 60-80 (lanes 1-3 merge into lane 0),
// a single-lane neck 80-100, widening 100-120 (1 -> 4) and exit 120-180. Same frame as the
// other scenes: forward traffic along +x below the centre line y = -1.75.
#include "sim/scene_catalog.h"

namespace copo::sim {

std::shared_ptr<const RoadNetwork> build_bottleneck() {
  auto net = std::make_shared<RoadNetwork>("bottleneck");
  const auto Y = LineType::kContinuousYellow;
  const auto W = LineType::kContinuousWhite;
  const auto B = LineType::kBroken;
  const std::vector<double> four{0, 1, 2, 3}, merged{0, 0, 0, 0}, one{0};
  for (int dir : {+1, -1}) {
    CorridorBuilder c(*net, dir, dir > 0 ? "east_" : "west_", 180.0);
    const int entry = c.section("entry", 0, 60, four, four, Y, B, W);
    c.section("narrow", 60, 80, four, merged, Y, B, W);
    c.section("neck", 80, 100, one, one, Y, B, W);
    c.section("widen", 100, 120, merged, four, Y, B, W);
    const int exit = c.section("exit", 120, 180, four, four, Y, B, W);
    net->mutable_road(entry).spawn = true;
    net->mutable_road(exit).destination = true;
  }
  net->finalize();
  return net;
}

}  // namespace copo::sim
