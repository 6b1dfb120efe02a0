#include "sim/render/render_session.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "common/logging.h"
#include "common/random.h"
#include "sim/idm_driver.h"
#include "sim/reference_actions.h"
#include "sim/render/top_down_renderer.h"
#include "sim/render/trajectory_renderer.h"
#include "sim/render/video_writer.h"
#include "sim/route_follower.h"
#include "sim/scene.h"

namespace copo::render {

using copo::sim::AgentAction;
using copo::sim::Scene;

// Combinations that CLI11's per-flag checks cannot see; the message names the flag.
void validate(const RenderRequest& f) {
  if (f.window < 1)
    throw std::invalid_argument("--window must be at least 1 (got " + std::to_string(f.window) +
                                ")");
  const int span = 2 * f.window + 1;
  if (f.trajectory && f.steps < span)
    throw std::invalid_argument("--steps " + std::to_string(f.steps) + " is too few for " +
                                "--trajectory with --window " + std::to_string(f.window) +
                                ": it needs at least 2 * window + 1 = " + std::to_string(span));
}

namespace {

// The actions of this step's alive agents under one of the simple policies.
void simple_policy_actions(const RenderRequest& f, const Scene& scene, int t,
                           const copo::sim::RouteFollower& follower, copo::sim::IdmDriver& idm,
                           copo::Rng& rng, std::vector<AgentAction>& actions) {
  if (f.policy == "idm") {
    idm.act_all(scene, actions);
    return;
  }
  if (f.policy == "follow") {
    follower.act_all(scene, actions);
    return;
  }
  actions.clear();
  for (const auto& a : scene.last().agents) {
    if (a.done) continue;
    copo::sim::Action act;
    if (f.policy == "random") {
      act = {static_cast<float>(rng.uniform(-1, 1)), static_cast<float>(rng.uniform(-1, 1))};
    } else {
      act = copo::sim::sinusoid_action(a.id, t);
    }
    actions.push_back({a.id, act});
  }
}

}  // namespace

void render_session(const RenderRequest& f, const copo::sim::SceneConfig* given,
                    const ActionSource& source) {
  copo::sim::SceneConfig config;
  config.scene = f.scene_name;
  for (const auto& kv : f.overrides) copo::sim::apply_scene_override(config, kv);
  Scene scene(given ? *given : config);
  scene.reset(f.seed);

  copo::render::RenderOptions frame_options;
  if (f.width > 0) frame_options.width_px = f.width;
  frame_options.draw_ids = f.ids;
  std::unique_ptr<copo::render::VideoWriter> video;
  if (!f.video.empty())
    video = std::make_unique<copo::render::VideoWriter>(f.video, f.fps, frame_options);

  // The trajectory window is the last 2 * window + 1 steps: `window` past positions, the
  // centre step, and `window` future positions.
  const int span = 2 * f.window + 1;
  copo::render::TrajectoryWindow recorded;
  recorded.first_step = f.steps - span + 1;

  copo::sim::RouteFollower follower;
  copo::sim::IdmDriver idm;
  copo::Rng rng(f.seed ^ 0x5eedULL);
  std::vector<AgentAction> actions;
  for (int t = 0; t < f.steps && !scene.episode_done(); ++t) {
    if (source)
      source(scene, t, actions);
    else
      simple_policy_actions(f, scene, t, follower, idm, rng, actions);
    scene.step(actions);
    if (f.trajectory && t >= f.steps - span) {
      recorded.snapshots.emplace_back();
      scene.vehicles(recorded.snapshots.back());
    }
    if (video) video->add_frame(scene);
  }
  using copo::sim::Termination;
  const copo::sim::TerminationTally& ended = scene.counts(false).ended;
  spdlog::info("{} at step {}, {} alive; so far {} success, {} crash, {} out of road",
               scene.config().scene, scene.episode_step(), scene.num_alive(),
               ended.count(Termination::kSuccess), ended.count(Termination::kCrash),
               ended.count(Termination::kOutOfRoad));

  if (f.trajectory) {
    const int recorded_steps = static_cast<int>(recorded.snapshots.size());
    if (recorded_steps == 0)
      throw std::runtime_error("the episode ended at step " + std::to_string(scene.episode_step()) +
                               ", before the trajectory window; lower --steps");
    if (recorded_steps < span)
      spdlog::warn("the episode ended at step {}: the trajectory has {} of {} steps",
                   scene.episode_step(), recorded_steps, span);
    recorded.centre_index = std::min(f.window, recorded_steps - 1);
    copo::render::TrajectoryOptions opt;
    if (f.width > 0) opt.width_px = f.width;
    opt.draw_ids = f.ids;
    copo::render::render_trajectory_png(scene.network(), recorded, f.out, opt);
    spdlog::info("wrote trajectory plot {} (steps {}-{})", f.out, recorded.first_step,
                 recorded.first_step + recorded_steps - 1);
  } else {
    copo::render::render_scene_png(scene, f.out, frame_options);
    spdlog::info("wrote {}", f.out);
  }
  if (video) {
    video->finish();
    spdlog::info("wrote video {} ({} frames at {} fps)", f.video, video->frames(), f.fps);
  }
}

}  // namespace copo::render
