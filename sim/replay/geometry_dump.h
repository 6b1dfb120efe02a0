#pragma once
// Our road network in MetaDrive's reported frame, as JSON (copo_replay --geometry): every lane's
// centre line sampled every metre, its width and line types in MetaDrive's terms, and the spawn
// slots. tests/fidelity/geometry_check.py matches it against MetaDrive's geometry dump.
#include <string>

#include "sim/scene_config.h"

namespace copo::sim::replay {

// Our network of config.scene (its road_network_version, and its spawn slots as
// spawn_slots_from_road_start says) in MetaDrive's frame, as JSON.
std::string geometry_json(const SceneConfig& config);

}  // namespace copo::sim::replay
