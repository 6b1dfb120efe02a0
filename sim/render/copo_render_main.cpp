// copo_render: steps a scene with a simple policy and writes a top-down PNG.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>

#include "common/logging.h"
#include "common/random.h"
#include "sim/render/top_down_renderer.h"
#include "sim/route_follower.h"
#include "sim/scene.h"

int main(int argc, char** argv) {
  CLI::App app{"Render a top-down picture of a scene after N steps of a simple policy"};
  std::string scene_name = "roundabout", out = "frame.png", policy = "follow", log_level;
  int steps = 200, width = 1200;
  uint64_t seed = 0;
  std::vector<std::string> overrides;
  bool ids = false;
  app.add_option("--scene", scene_name, "roundabout | intersection");
  app.add_option("--steps", steps, "env steps before the picture")->check(CLI::NonNegativeNumber);
  app.add_option("--out", out, "output PNG path");
  app.add_option("--policy", policy, "follow (lane follower) | random | sinusoid")
      ->check(CLI::IsMember({"follow", "random", "sinusoid"}));
  app.add_option("--seed", seed, "episode seed");
  app.add_option("--width", width, "image width in pixels")->check(CLI::Range(100, 10000));
  app.add_option("--set", overrides, "scene config override key=value (repeatable)");
  app.add_flag("--ids", ids, "draw agent ids");
  app.add_option("--log-level", log_level,
                 "trace|debug|info|warn|error (default: $COPO_LOG_LEVEL or info)");
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
    copo::sim::SceneConfig config;
    config.scene = scene_name;
    for (const auto& kv : overrides) copo::sim::apply_scene_override(config, kv);
    copo::sim::Scene scene(config);
    scene.reset(seed);
    copo::sim::RouteFollower follower;
    copo::Rng rng(seed ^ 0x5eedULL);
    std::vector<copo::sim::AgentAction> actions;
    int successes = 0, crashes = 0, out_of_road = 0;
    for (int t = 0; t < steps && !scene.episode_done(); ++t) {
      if (policy == "follow") {
        follower.act_all(scene, actions);
      } else {
        actions.clear();
        for (const auto& a : scene.last().agents) {
          if (a.done) continue;
          copo::sim::Action act;
          if (policy == "random") {
            act = {static_cast<float>(rng.uniform(-1, 1)), static_cast<float>(rng.uniform(-1, 1))};
          } else {
            act = {static_cast<float>(0.15 * std::sin(0.05 * t + a.id)), 1.0f};
          }
          actions.push_back({a.id, act});
        }
      }
      for (const auto& a : scene.step(actions).agents) {
        successes += a.info.termination == copo::sim::Termination::kSuccess;
        crashes += a.info.termination == copo::sim::Termination::kCrash;
        out_of_road += a.info.termination == copo::sim::Termination::kOutOfRoad;
      }
    }
    copo::render::RenderOptions opt;
    opt.width_px = width;
    opt.draw_ids = ids;
    copo::render::render_scene_png(scene, out, opt);
    spdlog::info("wrote {} ({} at step {}, {} alive; so far {} success, {} crash, {} out of road)",
                 out, scene_name, scene.episode_step(), scene.num_alive(), successes, crashes,
                 out_of_road);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_render: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
