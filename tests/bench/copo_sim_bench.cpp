// copo_sim_bench: measures env steps/s of a scene with observations, and the same scene's
// Bullet world stepped alone (same vehicles, substeps and actions), and prints one JSON object.
// Default actions: full throttle with a small steering sinusoid, so that agents drive, crash and
// respawn. `--policy idm` drives every agent with the rule-based driver and, with `--episodes`,
// reports its success / crash / out-of-road rates over all agents that ended.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "common/logging.h"
#include "sim/idm_driver.h"
#include "sim/reference_actions.h"
#include "sim/route_follower.h"
#include "sim/scene.h"

namespace {

using Clock = std::chrono::steady_clock;
using copo::sim::AgentAction;
using copo::sim::Termination;

void sinusoid_actions(const copo::sim::StepResult& r, int t, std::vector<AgentAction>& out) {
  out.clear();
  for (const auto& a : r.agents) {
    if (a.done) continue;
    out.push_back({a.id, copo::sim::sinusoid_action(a.id, t)});
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulator speed benchmark (prints JSON)"};
  std::string scene_name = "roundabout", log_level, policy = "sinusoid";
  int agents = -1, steps = 2000, episodes_wanted = 0;
  uint64_t seed = 1;
  bool json = false;
  std::vector<std::string> overrides;
  app.add_option("--scene", scene_name,
                 "roundabout | intersection | tollgate | bottleneck | parking_lot");
  app.add_option("--agents", agents, "agents at reset (default: the scene's default)");
  app.add_option("--steps", steps, "env steps to time (ignored with --episodes)")
      ->check(CLI::PositiveNumber);
  app.add_option("--episodes", episodes_wanted, "run this many whole episodes instead of --steps")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed of the first episode (episode k uses seed + k)");
  app.add_option("--policy", policy,
                 "sinusoid: full throttle, small steering sinusoid (the reference load); "
                 "follow: the lane follower; idm: the rule-based driver")
      ->check(CLI::IsMember({"sinusoid", "follow", "idm"}));
  app.add_option("--set", overrides, "scene config override key=value (repeatable)");
  app.add_flag("--json", json, "print only the JSON object");
  app.add_option("--log-level", log_level, "log level");
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging(log_level);
    copo::sim::SceneConfig config;
    config.scene = scene_name;
    config.num_agents = agents;
    for (const auto& kv : overrides) copo::sim::apply_scene_override(config, kv);
    copo::sim::Scene scene(config);
    std::vector<AgentAction> actions;
    copo::sim::RouteFollower follower;
    copo::sim::IdmDriver idm;

    // Full step: physics, localisation, rewards, terminations, respawns, observations. Only
    // step() is timed (scene.timings()); the policy is not.
    long agent_steps = 0, episodes = 0, spawned = 0, env_steps = 0;
    const copo::sim::StepResult* r = &scene.reset(seed);
    scene.reset_timings();
    // The scene's own per-episode tallies, summed over episodes: learning agents, and the
    // rule-based vehicles of --set idm_fraction.
    copo::sim::TerminationTally learners, rule_based;
    auto tally = [&] {
      spawned += scene.counts(false).spawned;
      learners += scene.counts(false).ended;
      rule_based += scene.counts(true).ended;
    };
    for (int t = 0;; ++t) {
      if (r->episode_done) {
        tally();
        ++episodes;
        if (episodes_wanted > 0 && episodes >= episodes_wanted) break;
        r = &scene.reset(seed + episodes);
      }
      if (episodes_wanted == 0 && t >= steps) {
        tally();
        break;
      }
      if (policy == "follow")
        follower.act_all(scene, actions);
      else if (policy == "idm")
        idm.act_all(scene, actions);
      else
        sinusoid_actions(*r, t, actions);
      agent_steps += static_cast<long>(actions.size());
      r = &scene.step(actions);
      ++env_steps;
    }
    const double full_s = scene.timings().step_s;
    const double physics_in_run_s = scene.timings().physics_s;

    // Bullet alone: the same vehicles, substeps and actions, nothing else.
    r = &scene.reset(seed);
    std::vector<AgentAction> fixed;
    sinusoid_actions(*r, 0, fixed);
    const int bullet_steps = static_cast<int>(std::min<long>(env_steps, 5000));
    const auto t1 = Clock::now();
    for (int t = 0; t < bullet_steps; ++t) {
      for (auto& a : fixed)
        a.action.steering = static_cast<float>(0.1 * std::sin(0.1 * t + 0.7 * a.id));
      scene.step_physics_only(fixed);
    }
    const double bullet_s = std::chrono::duration<double>(Clock::now() - t1).count();

    const double env_sps = env_steps / full_s;
    const double bullet_sps = bullet_steps / bullet_s;
    std::printf(
        "{\"scene\": \"%s\", \"agents\": %d, \"obs_dim\": %d, \"policy\": \"%s\", \"steps\": %ld, "
        "\"episodes\": %ld, \"env_steps_per_s\": %.1f, \"agent_steps_per_s\": %.1f, "
        "\"mean_alive_agents\": %.2f, \"bullet_only_env_steps_per_s\": %.1f, "
        "\"step_over_bullet_ratio\": %.3f, \"step_over_in_run_physics_ratio\": %.3f, "
        "\"us_per_agent_step\": %.3f, \"agents_spawned\": %ld, \"agents_ended\": %ld, "
        "\"success_rate\": %.4f, \"crash_rate\": %.4f, \"out_of_road_rate\": %.4f, "
        "\"max_step_rate\": %.4f, \"rule_based_ended\": %ld, \"rule_based_success_rate\": %.4f, "
        "\"rule_based_crash_rate\": %.4f, \"rule_based_out_of_road_rate\": %.4f}\n",
        scene_name.c_str(), scene.config().num_agents, scene.obs_dim(), policy.c_str(), env_steps,
        episodes, env_sps, agent_steps / full_s, static_cast<double>(agent_steps) / env_steps,
        bullet_sps, bullet_sps / env_sps, full_s / physics_in_run_s, 1e6 * full_s / agent_steps,
        spawned, learners.total(), learners.rate(Termination::kSuccess),
        learners.rate(Termination::kCrash), learners.rate(Termination::kOutOfRoad),
        learners.rate(Termination::kMaxStep), rule_based.total(),
        rule_based.rate(Termination::kSuccess), rule_based.rate(Termination::kCrash),
        rule_based.rate(Termination::kOutOfRoad));
    if (!json) std::fprintf(stderr, "(--json prints only the object above)\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_sim_bench: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
