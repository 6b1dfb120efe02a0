#pragma once
// Experiment configs in protobuf text format (common/proto/experiment.proto). A config names a
// preset ("paper", the seed's Table 1, the default; or "authors-code", the released code's
// values); fields it sets override the preset. Every error names the file, the line and the
// field: "deploy/configs/x.pbtxt:7: lr: must be a positive number".
#include <string>
#include <vector>

#include "actor/train_config.h"
#include "common/proto/experiment.pb.h"

namespace copo::learner {

// The preset's values ("paper" or "authors-code"); throws ConfigError for another name.
TrainConfig preset(const std::string& name);

// A config file, with "key=value" settings on top (set_experiment_field). `merged`, when given,
// receives the message that was resolved (the file with the settings), to be written as the
// run's config. An error names the file and line, or the setting.
TrainConfig load_experiment_file(const std::string& path,
                                 const std::vector<std::string>& settings = {},
                                 proto::Experiment* merged = nullptr);
TrainConfig parse_experiment_text(const std::string& text, const std::string& source,
                                  const std::vector<std::string>& settings = {},
                                  proto::Experiment* merged = nullptr);

// Sets one field from "key=value", parsed against the schema (common/config/proto_fields.h):
// top-level fields by name ("seed=3"), scene ones by name or path ("lidar_range=30",
// "scene.reward.success_reward=5", "reward.success_reward=5"), "scene=NAME" for the scene.
// Returns the field's path; throws ConfigError naming the field.
std::string set_experiment_field(proto::Experiment& e, const std::string& key_value);
// The message as protobuf text (a run's config.pbtxt).
std::string experiment_text(const proto::Experiment& e);

// The config as a message (written into checkpoints), and back.
proto::Experiment to_proto(const TrainConfig& c);
TrainConfig from_proto(const proto::Experiment& e);
// A config saved in a checkpoint. A field it lacks was written before the field existed, and
// takes the value the code used then rather than today's default (lcf_gradient
// "product_of_means", neighbourhood "acted", respawn_rule "fill_in_order", one scene with the
// batch's steps consecutive), so that an old run keeps its meaning when resumed or evaluated.
TrainConfig from_saved_proto(const proto::Experiment& e);
// The first setting in which `resumed` would train differently from `saved`, as
// "neighbourhood: \"acted\" in the checkpoint, \"active_after_step\" here"; empty when they
// agree. The step budget and where the products run (matmul, precision) may differ.
std::string training_difference(const TrainConfig& saved, const TrainConfig& resumed);

}  // namespace copo::learner
