#pragma once
// Experiment configs in protobuf text format (common/proto/experiment.proto). A config names a
// preset ("paper", the seed's Table 1, the default; or "authors-code", the released code's
// values); fields it sets override the preset. Every error names the file, the line and the
// field: "deploy/configs/x.pbtxt:7: lr: must be a positive number".
#include <string>

#include "common/proto/experiment.pb.h"
#include "learner/train_config.h"

namespace copo::learner {

// The preset's values ("paper" or "authors-code"); throws ConfigError for another name.
TrainConfig preset(const std::string& name);

TrainConfig load_experiment_file(const std::string& path);
TrainConfig parse_experiment_text(const std::string& text, const std::string& source);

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
