#pragma once
// N scenes stepped together in C++ (Python's copo_sdp.VectorEnv), exchanging fixed-shape
// arrays: slot m of scene e holds one learning agent from its first observation to the step in
// which it ends. Up to 2 x num_agents slots per scene: the agents that acted in a step (at most
// num_agents) plus those that spawned in it (at most num_agents) report side by side.
// Auto-reset happens on the step after a scene's episode ended (its actions are ignored then).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "actor/neighbourhood_reward.h"
#include "sim/scene.h"

namespace copo::python {

class VectorEnv {
 public:
  VectorEnv(const sim::SceneConfig& config, int num_envs, int threads, double neighbourhood_radius);

  int num_envs() const { return static_cast<int>(scenes_.size()); }
  int max_agents() const { return max_agents_; }
  int obs_dim() const { return obs_dim_; }
  const sim::Scene& scene(int e) const { return *scenes_.at(e); }

  // Resets every scene; scene e's episodes use seeds seeds[e], seeds[e] + 1, ...
  void reset(const std::vector<uint64_t>& seeds);
  // actions: [num_envs, max_agents, 2], read for the slots alive before the step.
  void step(const float* actions);

  // The arrays, [num_envs, max_agents(, obs_dim)], rewritten by every reset() and step().
  std::vector<float> obs;              // this step's observation (the last one when it ended)
  std::vector<uint8_t> alive;          // acts in the next step
  std::vector<uint8_t> valid;          // reported this step (alive, just ended or spawned)
  std::vector<int32_t> ids;            // agent id, -1 for an empty slot
  std::vector<float> rewards;          // individual reward of this step
  std::vector<float> neighbourhood;    // mean reward of the others within the radius
  std::vector<float> global;           // mean reward of every agent that acted (per scene)
  std::vector<uint8_t> terminated;     // ended by success, crash or out of road
  std::vector<uint8_t> truncated;      // ended by a step limit
  std::vector<int8_t> termination;     // sim::Termination of the end
  std::vector<uint8_t> spawned;        // first observation this step
  std::vector<uint8_t> episode_reset;  // per scene: this step began a new episode
  std::vector<int64_t> episode_seed;   // per scene: the seed of its current episode

 private:
  void write_result(int e, const sim::StepResult& r, bool fresh);
  void step_one(int e, const float* actions);

  std::vector<std::unique_ptr<sim::Scene>> scenes_;
  int max_agents_ = 0, obs_dim_ = 0, threads_ = 1;
  double radius_;
  std::vector<std::vector<int>> slot_of_id_;  // per scene: agent id -> slot (-1)
  std::vector<uint8_t> needs_reset_;
  std::vector<std::vector<sim::AgentAction>> actions_;
  std::vector<std::vector<float>> r_n_;
  std::vector<std::vector<const sim::AgentStep*>> candidates_;
};

}  // namespace copo::python
