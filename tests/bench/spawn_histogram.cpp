// copo_spawn_histogram: where each respawn rule puts new vehicles. Runs every scene under
// "fill_in_order" and "one_random" (sim/scene_config.h) for N episodes with every vehicle driven
// by the rule-based driver (a steady flow, where one vacancy at a time is the normal state), and
// prints, per scene and rule, the respawns on each entry road, their share, and the share of the
// entry slots the road has (what a uniformly random slot gives). Prints JSON.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "common/logging.h"
#include "sim/scene.h"
#include "sim/scene_catalog.h"

int main(int argc, char** argv) {
  CLI::App app{"Respawn-road histogram per scene and respawn rule (prints JSON)"};
  int episodes = 20, horizon = 1000;
  std::vector<std::string> scenes = {"roundabout", "intersection", "tollgate", "bottleneck",
                                     "parking_lot"};
  app.add_option("--episodes", episodes, "episodes per scene and rule")
      ->check(CLI::Range(1, 10000));
  app.add_option("--horizon", horizon, "env steps per episode")->check(CLI::Range(1, 100000));
  app.add_option("--scenes", scenes, "scenes");
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging("warn");
    std::printf("[\n");
    bool first = true;
    for (const std::string& name : scenes) {
      for (const char* rule : {"fill_in_order", "one_random"}) {
        copo::sim::SceneConfig c;
        c.scene = name;
        c.horizon = horizon;
        c.idm_fraction = 1.0;
        c.respawn_rule = rule;
        c = copo::sim::resolve_scene_config(c);
        copo::sim::Scene scene(c);
        const auto& net = scene.network();
        std::vector<long> count(net.num_roads(), 0);
        std::vector<int> slots(net.num_roads(), 0);
        for (const auto& slot : net.spawn_slots())
          if (slot.index == 0) ++slots[slot.road];
        long total = 0, total_slots = 0;
        for (int e = 0; e < episodes; ++e) {
          scene.reset(1000 + e);
          while (!scene.step({}).episode_done) {
          }
          for (int r = 0; r < net.num_roads(); ++r) count[r] += scene.respawns_by_road()[r];
        }
        for (int r = 0; r < net.num_roads(); ++r) {
          total += count[r];
          total_slots += slots[r];
        }
        // Pearson's chi-square of the counts against slot-proportional expectation.
        double chi2 = 0;
        int roads = 0;
        for (int r = 0; r < net.num_roads(); ++r) {
          if (slots[r] == 0) continue;
          ++roads;
          const double expect = double(total) * slots[r] / total_slots;
          if (expect > 0) chi2 += (count[r] - expect) * (count[r] - expect) / expect;
        }
        std::printf(
            "%s  {\"scene\": \"%s\", \"respawn_rule\": \"%s\", \"episodes\": %d, "
            "\"respawns\": %ld, \"entry_roads\": %d, \"chi2_vs_slots\": %.1f, "
            "\"dof\": %d, \"roads\": [",
            first ? "" : ",\n", name.c_str(), rule, episodes, total, roads, chi2, roads - 1);
        first = false;
        bool first_road = true;
        for (int r = 0; r < net.num_roads(); ++r) {
          if (slots[r] == 0) continue;
          std::printf(
              "%s\n    {\"road\": \"%s\", \"slots\": %d, \"respawns\": %ld, \"share\": "
              "%.3f, \"slot_share\": %.3f}",
              first_road ? "" : ",", net.road(r).name.c_str(), slots[r], count[r],
              total > 0 ? double(count[r]) / total : 0.0, double(slots[r]) / total_slots);
          first_road = false;
        }
        std::printf("]}");
        std::fflush(stdout);
      }
    }
    std::printf("\n]\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_spawn_histogram: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
