#pragma once
// What copo_render does, as a function: steps a scene with a simple policy (idm, follow, random,
// sinusoid) or a given action source (a trained policy) and writes a top-down PNG, or a
// trajectory plot of the last steps, and optionally an MP4 of every step.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/scene.h"

namespace copo::render {

struct RenderRequest {
  std::string scene_name = "roundabout", out = "frame.png", policy = "follow", log_level;
  int steps = 200;
  int width = 0;  // 0: each picture's own default
  uint64_t seed = 0;
  std::vector<std::string> overrides;
  bool ids = false;
  bool trajectory = false;
  int window = 25;
  std::string video;
  int fps = 10;
};

// Checks the combinations per-flag checks cannot see; throws std::invalid_argument naming the
// flag.
void validate(const RenderRequest& f);
// The actions of the scene's alive agents before step t (a trained policy).
using ActionSource = std::function<void(const sim::Scene&, int t, std::vector<sim::AgentAction>&)>;

// Throws ConfigError for a bad scene setting, std::runtime_error for a picture it cannot make.
// `config`: the scene to render instead of f.scene_name with f.overrides; `source`: the agents'
// actions instead of f.policy.
void render_session(const RenderRequest& f, const sim::SceneConfig* config = nullptr,
                    const ActionSource& source = {});

}  // namespace copo::render
