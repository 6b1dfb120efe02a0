// copo_replay: replays a MetaDrive 0.2.5 trace in our scene and prints how far apart they are
// (sim/replay/trace_replay.h), or dumps our road network in MetaDrive's frame (--geometry).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "sim/replay/geometry_dump.h"
#include "sim/replay/metadrive_trace.h"
#include "sim/replay/trace_replay.h"
#include "sim/scene_catalog.h"
#include "sim/scene_config.h"

int main(int argc, char** argv) {
  CLI::App app{"Replay a MetaDrive trace in our scene and compare, or dump our geometry"};
  std::string trace_path, scene;
  bool json = false, endings = false, geometry = false, per_step = false, obs0 = false;
  copo::sim::replay::ReplayOptions options;
  app.add_option("--trace", trace_path, "a trace in the shared format (FILE.csv or FILE.csv.gz)");
  app.add_option("--scene", scene, "our scene name")->required();
  app.add_flag("--json", json, "print one JSON object (the default output)");
  app.add_flag("--endings", endings, "list every agent's first ending, MetaDrive's and ours");
  app.add_option("--done-window", options.done_window, "env steps of done_agreement (100)")
      ->check(CLI::PositiveNumber);
  app.add_option("--done-tolerance", options.done_tolerance, "steps apart that agree (2)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--delay-done", options.delay_done, "our delay_done for the replay (25)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--per-step", per_step,
               "dynamics: print a CSV of MetaDrive's and our pose and speed at every step instead");
  app.add_flag("--obs0", obs0,
               "multi-agent: print a CSV of every agent's step-0 observation, MetaDrive's and "
               "ours (and AGENT@STEP for the later ones compared), instead");
  app.add_option("--set", options.overrides,
                 "a scene setting key=value for the replay (repeatable), e.g. spawn_at_rest=true");
  app.add_flag("--geometry", geometry, "print our road network in MetaDrive's frame instead");
  CLI11_PARSE(app, argc, argv);
  (void)json;  // JSON is the only output; the flag is accepted for scripts that say so
  try {
    copo::sim::scene_spec(scene);  // a clear error for an unknown scene
    if (geometry) {
      copo::sim::SceneConfig config;  // --set road_network_version=1: the network as it was
      config.scene = scene;
      for (const auto& kv : options.overrides) copo::sim::apply_scene_override(config, kv);
      std::printf("%s\n", copo::sim::replay::geometry_json(config).c_str());
      return 0;
    }
    if (trace_path.empty()) {
      std::fprintf(stderr, "copo_replay: --trace is required (or --geometry)\n");
      return 2;
    }
    options.scene = scene;
    const auto trace = copo::sim::replay::read_trace(trace_path);
    const auto report = copo::sim::replay::replay_trace(trace, options);
    if (obs0) {
      std::printf("agent,index,metadrive,ours\n");
      for (const auto& o : report.obs0)
        for (size_t k = 0; k < o.ours.size(); ++k)
          std::printf("%s,%zu,%.6f,%.6f\n", o.agent.c_str(), k, o.metadrive[k], o.ours[k]);
      return 0;
    }
    if (per_step) {
      std::printf("step,md_x,md_y,md_heading,md_speed_kmh,x,y,heading,speed_kmh\n");
      for (const auto& p : report.per_step)
        std::printf("%d,%.4f,%.4f,%.5f,%.3f,%.4f,%.4f,%.5f,%.3f\n", p.step, p.md_x, p.md_y,
                    p.md_heading, p.md_speed_kmh, p.x, p.y, p.heading, p.speed_kmh);
      return 0;
    }
    std::printf("%s\n", copo::sim::replay::to_json(report, endings).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_replay: %s\n", e.what());
    return 2;
  }
  return 0;
}
