// copo_learner_bench: one full CoPO iteration (policy + 3 value nets, 5 epochs of 512-sample
// minibatches, the LCF step) on a synthetic batch of 1024 env steps x 40 agents, against a float
// GEMM of the same shapes measured in the same run. Prints one JSON object per thread count.
#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <chrono>
#include <cstdio>
#include <exception>

#include "common/logging.h"
#include "learner/copo_trainer.h"

namespace {

using Clock = std::chrono::steady_clock;
using copo::learner::Batch;
using copo::learner::Mat;
using copo::learner::Vec;

Batch synthetic_batch(int env_steps, int agents, int obs_dim, copo::Rng& rng) {
  Batch b;
  const int n = env_steps * agents;
  b.obs_dim = obs_dim;
  b.obs = Mat<float>::Random(obs_dim, n).array() * 0.5f + 0.5f;
  b.actions.resize(2, n);
  b.logp.resize(n);
  for (int i = 0; i < n; ++i) {
    b.actions(0, i) = static_cast<float>(rng.normal());
    b.actions(1, i) = static_cast<float>(rng.normal());
    b.logp(i) = static_cast<float>(
        -2.0 - 0.5 * (b.actions(0, i) * b.actions(0, i) + b.actions(1, i) * b.actions(1, i)));
  }
  for (int s = 0; s < 3; ++s) b.rewards[s] = Vec<float>::Random(n);
  b.lcf = Vec<float>::Random(n) * 0.2f;
  for (int a = 0; a < agents; ++a) b.segments.push_back({a * env_steps, env_steps, false, a});
  b.bootstrap_obs = Mat<float>::Random(obs_dim, agents);
  b.env_steps = env_steps;
  return b;
}

// Multiply-accumulates of one forward pass of an MLP.
double macs(const std::vector<int>& sizes) {
  double m = 0;
  for (size_t k = 0; k + 1 < sizes.size(); ++k) m += double(sizes[k]) * sizes[k + 1];
  return m;
}

// GFLOP/s of Eigen float GEMMs with the training shapes (a 512-sample minibatch through the
// hidden layers, forward and both backward products).
double gemm_peak(int obs_dim, int hidden, int mb, double seconds) {
  Mat<float> w1 = Mat<float>::Random(hidden, obs_dim), w2 = Mat<float>::Random(hidden, hidden);
  Mat<float> x = Mat<float>::Random(obs_dim, mb), h = Mat<float>::Random(hidden, mb), y(hidden, mb),
             g(hidden, hidden);
  double flops = 0;
  const auto t0 = Clock::now();
  int reps = 0;
  while (std::chrono::duration<double>(Clock::now() - t0).count() < seconds || reps < 3) {
    y.noalias() = w1 * x;
    y.noalias() += w2 * h;
    g.noalias() = y * h.transpose();
    h.noalias() = w2.transpose() * y;
    h *= 1e-3f;
    flops += 2.0 * (double(hidden) * obs_dim * mb + 3.0 * double(hidden) * hidden * mb);
    ++reps;
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  return flops / s / 1e9;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Learner benchmark: one CoPO iteration on a synthetic batch (prints JSON)"};
  int env_steps = 1024, agents = 40, obs_dim = 92, hidden = 256, max_threads = 2;
  bool json = false;
  app.add_option("--env-steps", env_steps, "env steps in the batch");
  app.add_option("--agents", agents, "agents per env step");
  app.add_option("--obs-dim", obs_dim, "observation size including the LCF feature");
  app.add_option("--hidden", hidden, "hidden units");
  app.add_option("--threads", max_threads, "measure 1 .. this many threads")
      ->check(CLI::Range(1, 64));
  app.add_flag("--json", json, "print only JSON");
  CLI11_PARSE(app, argc, argv);
  try {
    copo::init_logging("warn");
    copo::Rng rng(1);
    const Batch batch = synthetic_batch(env_steps, agents, obs_dim, rng);
    copo::learner::TrainConfig c;
    c.scene.scene = "roundabout";
    c.scene = copo::sim::resolve_scene_config(c.scene);
    c.algorithm = copo::learner::Algorithm::kCopo;
    c.hidden = hidden;
    const int n = batch.size();
    const double policy_macs = macs({obs_dim, hidden, hidden, 4}),
                 value_macs = macs({obs_dim, hidden, hidden, 1});
    // Forward + 2 backward products per layer = 3 x 2 flops per MAC per pass.
    const double per_epoch = 6.0 * (policy_macs + 3.0 * value_macs);
    const double before = 2.0 * (policy_macs + 3.0 * value_macs);  // old outputs and values
    const double lcf = 2.0 * 6.0 * policy_macs;                    // g1 and g2
    const double flops = double(n) * (c.sgd_epochs * per_epoch + before + lcf);
    for (int threads = 1; threads <= max_threads; ++threads) {
      Eigen::setNbThreads(threads);
      copo::learner::CopoTrainer trainer(c);
      if (trainer.collector().obs_dim() != obs_dim) throw std::runtime_error("obs dim mismatch");
      trainer.update(batch);  // warm-up
      const auto t0 = Clock::now();
      trainer.update(batch);
      const double s = std::chrono::duration<double>(Clock::now() - t0).count();
      const double peak = gemm_peak(obs_dim, hidden, c.minibatch, 1.0);
      std::printf(
          "{\"threads\": %d, \"eigen_threads\": %d, \"samples\": %d, \"iteration_s\": %.3f, "
          "\"samples_per_s\": %.0f, "
          "\"env_steps_per_s\": %.1f, \"achieved_gflops\": %.2f, \"gemm_peak_gflops\": %.2f, "
          "\"fraction_of_peak\": %.3f}\n",
          threads, Eigen::nbThreads(), n, s, n / s, env_steps / s, flops / s / 1e9, peak,
          flops / s / 1e9 / peak);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_learner_bench: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
