#pragma once
// Training hyper-parameters (copo.md): the seed paper's Table 1 defaults.
#include <cstdint>
#include <string>

#include "sim/scene_config.h"

namespace copo::learner {

// IPO: PPO on the individual reward. CoPO and its fixed-LCF ablation. MFPO: IPO with a
// mean-field critic. CL: IPO with an agent-count curriculum. CCPPO: IPO with a critic that sees
// the 4 nearest neighbours (concatenated).
enum class Algorithm { kIpo, kCopo, kCopoFixedLcf, kMfpo, kCl, kCcppo };
enum class CriticInput { kOwn, kMeanField, kConcat };
const char* algorithm_name(Algorithm a);
// Throws ConfigError on field "algorithm" for an unknown name.
Algorithm parse_algorithm(const std::string& name);

struct TrainConfig {
  sim::SceneConfig scene;
  Algorithm algorithm = Algorithm::kCopo;
  uint64_t seed = 0;
  long max_env_steps = 1000000;
  int env_steps_per_batch = 1024;  // env steps (one step of the whole scene) per train batch
  // Sampling layout (the authors' RLlib one): `num_envs` scenes stepped in turn, `fragment_length`
  // env steps each (0: the batch split evenly over the scenes); every trajectory is cut at a
  // fragment's end and bootstraps there. A batch is the whole rounds of num_envs fragments that
  // reach env_steps_per_batch: 1024 with 4 x 200 is 2 rounds, 1600 env steps, as in the authors'
  // runs. num_envs 1 with fragment_length 0 is this project's first layout (one scene, the
  // batch's steps consecutive). Per sampler: each actor of a distributed run steps its own.
  int num_envs = 4;
  int fragment_length = 200;
  int fragment_steps() const {
    return fragment_length > 0 ? fragment_length : (env_steps_per_batch + num_envs - 1) / num_envs;
  }
  long batch_env_steps() const {
    const long round = static_cast<long>(num_envs) * fragment_steps();
    return (env_steps_per_batch + round - 1) / round * round;
  }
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
  // Who is a neighbour in r^N (actor/neighbourhood_reward.h): "acted" (every agent that acted
  // this step, this project's first rule) or "active_after_step" (the authors' code, the default).
  std::string neighbourhood = "active_after_step";
  int hidden = 256;
  // LCF.
  double lcf_lr = 1e-4;
  int lcf_epochs = 5;
  double lcf_init_degrees = 0.0;  // initial mean angle (and the fixed one for kCopoFixedLcf)
  double lcf_init_std = 0.1;
  // The LCF meta-gradient: "product_of_means" (s = g1 . g2 once over the batch), "per_minibatch"
  // (s from each LCF minibatch, as the authors' code computes it; copo.md; the default) or
  // "per_sample"
  // (learner/lcf_update.h says how they differ).
  std::string lcf_gradient = "per_minibatch";
  bool per_sample_lcf_gradient() const { return lcf_gradient == "per_sample"; }
  // The learner's matrix products: "onednn" or "eigen" (the fp32 reference); oneDNN's precision
  // "auto", "fp32" or "bf16" (common/nn/dnnl_gemm.h). Actors sample in fp32 either way.
  std::string matmul = "onednn";
  std::string precision = "auto";
  // Threads of the update's tasks (oneDNN only): 2 computes the value nets beside the policy in
  // each minibatch, and the LCF step's two policy gradients side by side, on a second, persistent
  // thread; 1 runs them one after the other. Each product then runs on one thread. The two
  // group the value nets' products differently, so their results differ by float rounding.
  int update_threads = 2;

  double mean_field_radius = 10.0;  // MFPO neighbours
  double concat_radius = 40.0;      // CCPPO neighbours
  int concat_neighbours = 4;

  bool uses_lcf() const {
    return algorithm == Algorithm::kCopo || algorithm == Algorithm::kCopoFixedLcf;
  }
  CriticInput critic_input() const {
    if (algorithm == Algorithm::kMfpo) return CriticInput::kMeanField;
    if (algorithm == Algorithm::kCcppo) return CriticInput::kConcat;
    return CriticInput::kOwn;
  }
};

// The networks' input sizes for a config, without building a scene: the observation (plus the
// LCF feature for CoPO) and the critic's input (MFPO's mean field, CCPPO's neighbours).
struct NetworkInputs {
  int obs_dim = 0, critic_dim = 0;
};
NetworkInputs network_inputs(const TrainConfig& c);

// CL: the agent count for the stage of training at `env_steps` of `budget`: 25 %, 50 %, 75 %,
// 100 % of the scene's count, switching at 1/4, 1/2 and 3/4 of the budget.
int curriculum_agents(int full_count, long env_steps, long budget);

// Checks every field; throws ConfigError naming it.
void validate(const TrainConfig& c);

}  // namespace copo::learner
