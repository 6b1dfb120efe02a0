#pragma once
// The experiment flags that every training and evaluation tool shares: --config, --set and the
// short forms of common fields (--scene, --steps, --seed, ...). Each flag becomes a "key=value"
// setting parsed against the schema, so the tools and deploy/train.sh agree on every key.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "actor/train_config.h"
#include "common/proto/experiment.pb.h"

namespace copo::learner {

class ConfigFlags {
 public:
  // `short_forms`: also offer --scene, --algo, --steps, --seed, --batch, ... (copo_train).
  void add_to(CLI::App& app, bool short_forms);
  // The config file (or, without one, the paper preset on --scene / --algo) with the short
  // forms and then every --set applied, resolved and checked. `merged` receives the message.
  TrainConfig load(proto::Experiment* merged = nullptr) const;
  const std::string& config_path() const { return config_path_; }

 private:
  TrainConfig load_settings(proto::Experiment* merged) const;
  struct ShortForm {
    std::string flag, field, value;
    CLI::Option* option = nullptr;
  };
  std::string config_path_;
  std::vector<std::string> settings_;
  std::vector<ShortForm> short_forms_;
  CLI::Option* scene_option_ = nullptr;
};

}  // namespace copo::learner
