#pragma once
// Our road network in MetaDrive's reported frame, as JSON (copo_replay --geometry): every lane's
// centre line sampled every metre, its width and line types in MetaDrive's terms, and the spawn
// slots. tests/fidelity/geometry_check.py matches it against MetaDrive's geometry dump.
#include <string>

namespace copo::sim::replay {

std::string geometry_json(const std::string& scene);

}  // namespace copo::sim::replay
