// copo_sim_bench: measures env steps/s of a scene with observations, and the same scene's
// Bullet world stepped alone (same vehicles, substeps and actions), and prints one JSON object.
// Actions: full throttle with a small steering sinusoid, so that agents drive, crash and respawn.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "common/logging.h"
#include "sim/route_follower.h"
#include "sim/scene.h"

namespace {

using Clock = std::chrono::steady_clock;
using copo::sim::AgentAction;

void sinusoid_actions(const copo::sim::StepResult& r, int t, std::vector<AgentAction>& out) {
  out.clear();
  for (const auto& a : r.agents) {
    if (a.done) continue;
    out.push_back({a.id, {static_cast<float>(0.1 * std::sin(0.1 * t + 0.7 * a.id)), 1.0f}});
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulator speed benchmark (prints JSON)"};
  std::string scene_name = "roundabout", log_level;
  int agents = -1, steps = 2000;
  uint64_t seed = 1;
  bool json = false;
  std::string policy = "sinusoid";
  app.add_option("--scene", scene_name, "scene name");
  app.add_option("--agents", agents, "agents at reset (default: the scene's default)");
  app.add_option("--steps", steps, "env steps to time")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "episode seed");
  app.add_flag("--json", json, "print only the JSON object");
  app.add_option("--policy", policy,
                 "sinusoid: full throttle, small steering sinusoid (the reference load); "
                 "follow: the lane follower, which keeps most agents alive")
      ->check(CLI::IsMember({"sinusoid", "follow"}));
  app.add_option("--log-level", log_level, "log level");
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
    copo::sim::SceneConfig config;
    config.scene = scene_name;
    config.num_agents = agents;
    copo::sim::Scene scene(config);
    std::vector<AgentAction> actions;

    // Full step: physics, localisation, rewards, terminations, respawns, observations.
    long agent_steps = 0, episodes = 1, successes = 0, crashes = 0, out_of_road = 0, spawned = 0;
    const copo::sim::StepResult* r = &scene.reset(seed);
    spawned += static_cast<long>(r->agents.size());
    copo::sim::RouteFollower follower;
    scene.reset_timings();
    for (int t = 0; t < steps; ++t) {
      if (r->episode_done) {
        r = &scene.reset(seed + episodes++);
      }
      if (policy == "follow")
        follower.act_all(scene, actions);
      else
        sinusoid_actions(*r, t, actions);
      agent_steps += static_cast<long>(actions.size());
      r = &scene.step(actions);  // only step() is timed (scene.timings())
      for (const auto& a : r->agents) {
        spawned += a.spawned;
        successes += a.info.termination == copo::sim::Termination::kSuccess;
        crashes += a.info.termination == copo::sim::Termination::kCrash;
        out_of_road += a.info.termination == copo::sim::Termination::kOutOfRoad;
      }
    }
    const double full_s = scene.timings().step_s;
    const double physics_in_run_s = scene.timings().physics_s;

    // Bullet alone: the same vehicles, substeps and actions, nothing else.
    r = &scene.reset(seed);
    std::vector<AgentAction> fixed;
    sinusoid_actions(*r, 0, fixed);
    const auto t1 = Clock::now();
    for (int t = 0; t < steps; ++t) {
      for (auto& a : fixed)
        a.action.steering = static_cast<float>(0.1 * std::sin(0.1 * t + 0.7 * a.id));
      scene.step_physics_only(fixed);
    }
    const double bullet_s = std::chrono::duration<double>(Clock::now() - t1).count();

    const double env_sps = steps / full_s;
    const double bullet_sps = steps / bullet_s;
    std::printf(
        "{\"scene\": \"%s\", \"agents\": %d, \"obs_dim\": %d, \"steps\": %d, "
        "\"env_steps_per_s\": %.1f, \"agent_steps_per_s\": %.1f, \"mean_alive_agents\": %.2f, "
        "\"bullet_only_env_steps_per_s\": %.1f, \"step_over_bullet_ratio\": %.3f, "
        "\"step_over_in_run_physics_ratio\": %.3f, \"policy\": \"%s\", "
        "\"us_per_agent_step\": %.3f, \"episodes\": %ld, \"agents_spawned\": %ld, "
        "\"successes\": %ld, \"crashes\": %ld, \"out_of_road\": %ld}\n",
        scene_name.c_str(), scene.config().num_agents, scene.obs_dim(), steps, env_sps,
        agent_steps / full_s, static_cast<double>(agent_steps) / steps, bullet_sps,
        bullet_sps / env_sps, full_s / physics_in_run_s, policy.c_str(), 1e6 * full_s / agent_steps,
        episodes, spawned, successes, crashes, out_of_road);
    if (!json) std::fprintf(stderr, "(--json prints only the object above)\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_sim_bench: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
