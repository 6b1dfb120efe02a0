#include "actor/train_config.h"

#include <algorithm>
#include <cmath>

#include "common/config/config_error.h"
#include "sim/scene_catalog.h"

namespace copo::learner {

const char* algorithm_name(Algorithm a) {
  switch (a) {
    case Algorithm::kIpo:
      return "ipo";
    case Algorithm::kCopo:
      return "copo";
    case Algorithm::kCopoFixedLcf:
      return "copo_fixed_lcf";
    case Algorithm::kMfpo:
      return "mfpo";
    case Algorithm::kCl:
      return "cl";
    case Algorithm::kCcppo:
      return "ccppo";
  }
  return "unknown";
}

Algorithm parse_algorithm(const std::string& name) {
  if (name == "ipo") return Algorithm::kIpo;
  if (name == "copo") return Algorithm::kCopo;
  if (name == "copo_fixed_lcf") return Algorithm::kCopoFixedLcf;
  if (name == "mfpo") return Algorithm::kMfpo;
  if (name == "cl") return Algorithm::kCl;
  if (name == "ccppo") return Algorithm::kCcppo;
  throw ConfigError("algorithm", "unknown algorithm '" + name +
                                     "' (known: ipo, copo, copo_fixed_lcf, mfpo, cl, ccppo)");
}

int curriculum_agents(int full_count, long env_steps, long budget) {
  const long stage = std::min<long>(3, budget > 0 ? (4 * env_steps) / budget : 3);
  return std::max(1, static_cast<int>(std::lround(full_count * (stage + 1) / 4.0)));
}

NetworkInputs network_inputs(const TrainConfig& c) {
  NetworkInputs n;
  n.obs_dim =
      sim::scene_spec(c.scene.scene).observation.dim(c.scene.lidar_rays) + (c.uses_lcf() ? 1 : 0);
  switch (c.critic_input()) {
    case CriticInput::kOwn:
      n.critic_dim = n.obs_dim;
      break;
    case CriticInput::kMeanField:
      n.critic_dim = 2 * n.obs_dim + 2;
      break;
    case CriticInput::kConcat:
      n.critic_dim = n.obs_dim + c.concat_neighbours * (n.obs_dim + 2);
      break;
  }
  return n;
}

void validate(const TrainConfig& c) {
  auto require = [](bool ok, const std::string& field, const std::string& msg) {
    if (!ok) throw ConfigError(field, msg);
  };
  require(c.max_env_steps > 0, "max_env_steps", "must be positive");
  require(c.env_steps_per_batch > 0, "env_steps_per_batch", "must be positive");
  require(c.num_envs >= 1 && c.num_envs <= 64, "num_envs", "must be in [1, 64]");
  require(c.fragment_length >= 0 && c.fragment_length <= 100000, "fragment_length",
          "must be in [0, 100000] (0: the batch split over the scenes)");
  require(c.sgd_epochs > 0, "sgd_epochs", "must be positive");
  require(c.minibatch > 0, "minibatch", "must be positive");
  require(std::isfinite(c.lr) && c.lr > 0, "lr", "must be a positive number");
  require(std::isfinite(c.clip) && c.clip > 0 && c.clip < 1, "clip", "must be in (0, 1)");
  require(std::isfinite(c.vf_clip) && c.vf_clip > 0, "vf_clip", "must be positive");
  require(std::isfinite(c.kl_coef) && c.kl_coef >= 0, "kl_coef", "must be zero or positive");
  require(std::isfinite(c.kl_target) && c.kl_target > 0, "kl_target", "must be positive");
  for (auto [name, g] : {std::pair{"gamma_individual", c.gamma_individual},
                         {"gamma_neighbourhood", c.gamma_neighbourhood},
                         {"gamma_global", c.gamma_global},
                         {"lambda", c.lambda}})
    require(std::isfinite(g) && g >= 0 && g <= 1, name, "must be in [0, 1]");
  require(std::isfinite(c.neighbourhood_radius) && c.neighbourhood_radius > 0,
          "neighbourhood_radius", "must be positive");
  require(std::isfinite(c.mean_field_radius) && c.mean_field_radius > 0, "mean_field_radius",
          "must be positive");
  require(std::isfinite(c.concat_radius) && c.concat_radius > 0, "concat_radius",
          "must be positive");
  require(c.concat_neighbours >= 1 && c.concat_neighbours <= 64, "concat_neighbours",
          "must be in [1, 64]");
  require(c.hidden > 0 && c.hidden <= 4096, "hidden", "must be in [1, 4096]");
  require(std::isfinite(c.lcf_lr) && c.lcf_lr > 0, "lcf_lr", "must be positive");
  require(c.lcf_epochs >= 0, "lcf_epochs", "must be zero or positive");
  require(std::isfinite(c.lcf_init_degrees) && std::abs(c.lcf_init_degrees) < 90,
          "lcf_init_degrees", "must be in (-90, 90)");
  require(std::isfinite(c.lcf_init_std) && c.lcf_init_std > 0, "lcf_init_std", "must be positive");
  require(c.lcf_gradient == "product_of_means" || c.lcf_gradient == "per_sample" ||
              c.lcf_gradient == "per_minibatch",
          "lcf_gradient",
          "must be product_of_means, per_minibatch or per_sample, got '" + c.lcf_gradient + "'");
  require(c.neighbourhood == "acted" || c.neighbourhood == "active_after_step", "neighbourhood",
          "must be acted or active_after_step, got '" + c.neighbourhood + "'");
  require(c.matmul == "onednn" || c.matmul == "eigen", "matmul",
          "must be onednn or eigen, got '" + c.matmul + "'");
  require(c.precision == "auto" || c.precision == "fp32" || c.precision == "bf16", "precision",
          "must be auto, fp32 or bf16, got '" + c.precision + "'");
  require(c.update_threads == 1 || c.update_threads == 2, "update_threads",
          "must be 1 or 2, got " + std::to_string(c.update_threads));
  require(c.matmul == "onednn" || c.precision != "bf16", "precision",
          "bf16 needs matmul: \"onednn\" (the Eigen reference is fp32)");
}

}  // namespace copo::learner
