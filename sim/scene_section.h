#pragma once
// SceneConfig <-> the config schema's scene section (common/proto/experiment.proto), and the
// scene tools' "key=value" settings parsed against that section's descriptor.
#include "common/proto/experiment.pb.h"
#include "sim/scene_config.h"

namespace copo::sim {

// Every field (the -1 "scene's default" markers included), so that it converts back unchanged.
proto::SceneSection to_section(const SceneConfig& config);
// Copies the fields that `section` sets onto `config`; the others keep their values.
void apply_section(const proto::SceneSection& section, SceneConfig& config);

}  // namespace copo::sim
