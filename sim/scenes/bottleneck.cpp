// Bottleneck: 4 lanes per direction; entry 0-60, narrowing 60-80 (lanes 1-3 merge into lane 0),
// a single-lane neck 80-100, widening 100-120 (1 -> 4) and exit 120-180. Same frame as the
// other scenes: forward traffic along +x below the centre line y = -1.75; the opposite
// direction meets the same sections in reverse (the layout is symmetric about x = 90).
// Road network version 2 (MetaDrive's): lane 0 goes straight through the narrowing and the
// widening with no line on its right, and lanes 1-3 merge and split as S-curves of their own
// without lines; version 1: one fanned road with broken lines.
#include "sim/scene_catalog.h"
#include "sim/scenes/corridor.h"

namespace copo::sim {

static std::shared_ptr<const RoadNetwork> build_bottleneck(int version) {
  auto net = std::make_shared<RoadNetwork>("bottleneck");
  const auto Y = LineType::kContinuousYellow;
  const auto W = LineType::kContinuousWhite;
  const auto B = LineType::kBroken;
  const std::vector<double> four{0, 1, 2, 3}, merged{0, 0, 0, 0}, one{0};
  for (int dir : {+1, -1}) {
    // x of the section boundaries in this direction's order of travel.
    auto x = [&](double along) { return dir > 0 ? along : 180.0 - along; };
    CorridorBuilder c(*net, dir, dir > 0 ? "east_" : "west_");
    const int entry = c.section("entry", x(0), x(60), four, four, Y, B, W);
    if (version >= 2) {
      c.shift("narrow", x(60), x(80), 1, {{1, 0}, {2, 0}, {3, 0}}, Y, W);
      c.section("neck", x(80), x(100), one, one, Y, B, W);
      c.shift("widen", x(100), x(120), 1, {{0, 1}, {0, 2}, {0, 3}}, Y, W);
    } else {
      c.section("narrow", x(60), x(80), four, merged, Y, B, W);
      c.section("neck", x(80), x(100), one, one, Y, B, W);
      c.section("widen", x(100), x(120), merged, four, Y, B, W);
    }
    // Westward, from version 3: MetaDrive's destination road ends at x = 10, and the other
    // direction of its 10 m lead-in road follows it.
    const bool tail = dir < 0 && version >= 3;
    const int exit = c.section("exit", x(120), x(tail ? 170 : 180), four, four, Y, B, W);
    if (tail) c.section("exit_tail", x(170), x(180), four, four, Y, B, W);
    net->mutable_road(entry).spawn = true;
    // MetaDrive's 10 m lead-in road at the origin (spawn_from, line_split).
    if (dir > 0) net->mutable_road(entry).spawn_from = net->mutable_road(entry).line_split = 10.0;
    if (dir < 0 && !tail) net->mutable_road(exit).line_split = 50.0;
    net->mutable_road(exit).destination = true;
  }
  if (version >= 2) net->mark_road_edges_side();
  net->finalize();
  return net;
}

namespace {

SceneSpec bottleneck_spec() {
  SceneSpec spec;
  spec.name = "bottleneck";
  spec.order = 3;
  spec.default_agents = 20;
  spec.observation.side_rays = 4;
  spec.observation.side_range = 50.0;
  spec.observation.lane_line_rays = 4;
  spec.observation.lane_line_range = 20.0;
  spec.observation_size = 96;
  spec.build_network = build_bottleneck;
  // MultiAgentBottleneckEnv._is_out_of_road: white lines, off the lanes, the sidewalk, and the
  // yellow line (its cross_yellow_line_done is true by default); version 2 missed the last.
  spec.metadrive_out_of_road.yellow_line_from_version = 3;
  return spec;
}

const SceneRegistration kRegistration(bottleneck_spec());

}  // namespace

}  // namespace copo::sim
