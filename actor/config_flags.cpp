#include "actor/config_flags.h"

#include "actor/experiment_config.h"
#include "common/config/config_error.h"

namespace copo::learner {

void ConfigFlags::add_to(CLI::App& app, bool short_forms) {
  app.add_option("--config", config_path_,
                 "experiment config (protobuf text, deploy/configs/*.pbtxt); the flags below "
                 "override it");
  app.add_option("--set", settings_,
                 "a config field key=value, repeatable: top-level (seed=3, lr=1e-4) or scene "
                 "(num_agents=20, lidar_range=30, reward.success_reward=5); keys as in "
                 "common/proto/experiment.proto");
  if (!short_forms) return;
  short_forms_ = {{"--scene", "scene", "", nullptr},
                  {"--algo", "algorithm", "", nullptr},
                  {"--steps", "max_env_steps", "", nullptr},
                  {"--seed", "seed", "", nullptr},
                  {"--batch", "env_steps_per_batch", "", nullptr},
                  {"--epochs", "sgd_epochs", "", nullptr},
                  {"--minibatch", "minibatch", "", nullptr},
                  {"--hidden", "hidden", "", nullptr},
                  {"--lr", "lr", "", nullptr},
                  {"--kl-coef", "kl_coef", "", nullptr},
                  {"--lcf-deg", "lcf_init_degrees", "", nullptr},
                  {"--neighbourhood-radius", "neighbourhood_radius", "", nullptr},
                  {"--matmul", "matmul", "", nullptr},
                  {"--precision", "precision", "", nullptr}};
  for (ShortForm& s : short_forms_)
    s.option = app.add_option(s.flag, s.value, "config field " + s.field);
}

TrainConfig ConfigFlags::load(proto::Experiment* merged) const {
  try {
    return load_settings(merged);
  } catch (const ConfigError& e) {
    // Name a short form as the user wrote it ("--steps 0", not "--set max_env_steps=0").
    const std::string what = e.what();
    for (const ShortForm& s : short_forms_) {
      const std::string as_set = "--set " + s.field + "=" + s.value + ":";
      if (s.option && s.option->count() > 0 && what.rfind(as_set, 0) == 0)
        throw ConfigError(s.flag + " " + s.value + e.field().substr(as_set.size() - 1),
                          what.substr(e.field().size() + 2));
    }
    throw;
  }
}

TrainConfig ConfigFlags::load_settings(proto::Experiment* merged) const {
  std::vector<std::string> all;
  bool scene_given = false;
  for (const ShortForm& s : short_forms_) {
    if (!s.option || s.option->count() == 0) continue;
    all.push_back(s.field + "=" + s.value);
    scene_given |= s.field == "scene";
  }
  // Another scene than the file's: its own default agent count, not the file's.
  if (scene_given && !config_path_.empty()) all.push_back("scene.num_agents=-1");
  all.insert(all.end(), settings_.begin(), settings_.end());
  if (!config_path_.empty()) return load_experiment_file(config_path_, all, merged);
  std::vector<std::string> with_defaults = {"scene=intersection", "algorithm=copo"};
  with_defaults.insert(with_defaults.end(), all.begin(), all.end());
  return parse_experiment_text("", "the command line", with_defaults, merged);
}

}  // namespace copo::learner
