// copo_render: steps a scene with a simple policy, or a trained population (--checkpoint: an
// export or a checkpoint), and writes a top-down PNG, or a trajectory plot of the last steps
// (--trajectory), and optionally an MP4 of every step (--video); sim/render/render_session.h.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "common/logging.h"
#include "learner/gemm_threads.h"
#include "learner/population_eval.h"

int main(int argc, char** argv) {
  CLI::App app{"Render a top-down picture of a scene after N steps of a simple or trained policy"};
  copo::render::RenderRequest f;
  std::string trained;
  app.add_option("--scene", f.scene_name,
                 "roundabout | intersection | tollgate | bottleneck | parking_lot (with "
                 "--checkpoint: checked against the policy's)");
  app.add_option("--steps", f.steps, "env steps before the picture")->check(CLI::NonNegativeNumber);
  app.add_option("--out", f.out, "output PNG path (the trajectory plot with --trajectory)");
  auto* simple =
      app.add_option("--policy", f.policy,
                     "idm (rule-based driver) | follow (lane follower) | random | sinusoid")
          ->check(CLI::IsMember({"idm", "follow", "random", "sinusoid"}));
  app.add_option("--checkpoint,--export", trained,
                 "a trained population drives the agents: a policy export or a checkpoint")
      ->excludes(simple);
  app.add_option("--seed", f.seed, "episode seed");
  app.add_option("--width", f.width,
                 "image width in pixels (default 1200; 1600 for --trajectory, whose dots need "
                 "the room)")
      ->check(CLI::Range(100, 10000));
  app.add_option("--set", f.overrides, "a config field key=value (repeatable)");
  app.add_flag("--ids", f.ids, "draw agent ids");
  app.add_flag("--trajectory", f.trajectory,
               "write a trajectory plot instead: the past and future --window positions of "
               "every vehicle around step steps - window");
  app.add_option("--window", f.window, "trajectory half-window in steps (default 25)");
  app.add_option("--video", f.video, "also write an MP4 of every step's top-down view (ffmpeg)");
  app.add_option("--fps", f.fps, "video frames per second (default 10: real time, 0.1 s a step)")
      ->check(CLI::Range(1, 240));
  app.add_option("--log-level", f.log_level,
                 "trace|debug|info|warn|error (default: $COPO_LOG_LEVEL or info)");
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(f.log_level);
    copo::render::validate(f);
    if (trained.empty()) {
      copo::render::render_session(f);
      return 0;
    }
    copo::learner::use_gemm_threads(1);  // one scene's agents per pass: one thread is fastest
    if (app.count("--scene") == 0) f.scene_name.clear();
    copo::learner::render_trained(copo::learner::load_trained_policy(trained, f.overrides), f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_render: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
