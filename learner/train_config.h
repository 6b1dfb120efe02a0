#pragma once
// Training hyper-parameters (copo.md): the seed paper's Table 1 defaults.
#include <cstdint>
#include <string>

#include "sim/scene_config.h"

namespace copo::learner {

enum class Algorithm { kIpo, kCopo, kCopoFixedLcf };
const char* algorithm_name(Algorithm a);
// Throws ConfigError on field "algorithm" for an unknown name.
Algorithm parse_algorithm(const std::string& name);

struct TrainConfig {
  sim::SceneConfig scene;
  Algorithm algorithm = Algorithm::kCopo;
  uint64_t seed = 0;
  long max_env_steps = 1000000;
  int env_steps_per_batch = 1024;  // env steps (one step of the whole scene) per train batch
  int sgd_epochs = 5;
  int minibatch = 512;  // agent transitions
  double lr = 3e-4;
  double clip = 0.3;
  double vf_clip = 10.0;
  double kl_coef = 1.0;  // initial beta
  double kl_target = 0.01;
  double gamma_individual = 0.99, gamma_neighbourhood = 0.99, gamma_global = 1.0;
  double lambda = 0.95;
  double neighbourhood_radius = 10.0;
  int hidden = 256;
  // LCF.
  double lcf_lr = 1e-4;
  int lcf_epochs = 5;
  double lcf_init_degrees = 0.0;  // initial mean angle (and the fixed one for kCopoFixedLcf)
  double lcf_init_std = 0.1;

  bool uses_lcf() const { return algorithm != Algorithm::kIpo; }
};

// Checks every field; throws ConfigError naming it.
void validate(const TrainConfig& c);

}  // namespace copo::learner
