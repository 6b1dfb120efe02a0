// copo_learner_bench: one full CoPO update (policy + 3 value nets, 5 epochs of 512-sample
// minibatches, the LCF step) on a synthetic batch of 1024 env steps x 40 agents, in one run:
// the default configuration (oneDNN, precision "auto"), oneDNN fp32, and the Eigen fp32
// reference; the update's achieved matmul GFLOP/s against oneDNN matmuls of the same shapes and
// precision timed alone (peak_gflops); and actor inference (one agent batch) on Eigen and oneDNN.
// Prints one JSON object.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "common/logging.h"
#include "common/nn/dnnl_mlp.h"
#include "learner/gemm_threads.h"
#include "learner/local_trainer.h"

namespace {

using Clock = std::chrono::steady_clock;
using copo::learner::Batch;
using copo::learner::Mat;
using copo::learner::Vec;
namespace nn = copo::nn;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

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

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

struct UpdateTiming {
  double seconds = 0;
  double gflop = 0;  // matmul work of one update (oneDNN paths)
  std::string backend;
};

// The second of two updates (the first warms up the primitives and the caches).
UpdateTiming time_update(copo::learner::TrainConfig c, const Batch& batch) {
  copo::learner::LocalTrainer trainer(c);
  trainer.update(batch);
  UpdateTiming t;
  const uint64_t f0 = nn::gemm_flops();
  const auto t0 = Clock::now();
  trainer.update(batch);
  t.seconds = seconds_since(t0);
  t.gflop = double(nn::gemm_flops() - f0) / 1e9;
  t.backend = trainer.backend_description();
  return t;
}

// The products of one minibatch step (policy and the three value nets, forward and backward)
// with the update's shapes and precision, timed alone: what the update could reach if nothing
// but the matmuls ran.
double matmul_peak(int obs_dim, int hidden, int mb, bool bf16, double seconds) {
  struct Product {
    nn::GemmDesc d;
    std::vector<float> a32, b32, c;
    std::vector<uint16_t> a16, b16;
    std::vector<float> bias;
  };
  std::vector<Product> list;
  auto add = [&](int m, int k, int n, bool at, bool bt, bool bias, bool tanh) {
    Product p;
    p.d = nn::gemm_desc(m, k, n, at ? m : k, at, bt ? k : n, bt, n);
    p.d.bf16 = bf16;
    p.d.bias = bias;
    p.d.tanh = tanh;
    p.a32.assign(size_t(m) * k, 0.5f);
    p.b32.assign(size_t(k) * n, 0.01f);
    p.a16.assign(size_t(m) * k, 0x3f00);
    p.b16.assign(size_t(k) * n, 0x3c24);
    p.c.assign(size_t(m) * n, 0.0f);
    p.bias.assign(n, 0.0f);
    list.push_back(std::move(p));
  };
  // Forward, weight gradient and (but for the first layer) data gradient of each layer.
  auto net = [&](std::vector<int> sizes) {
    for (size_t k = 0; k + 1 < sizes.size(); ++k)
      add(mb, sizes[k], sizes[k + 1], false, false, true, k + 2 < sizes.size());
    for (size_t k = sizes.size() - 1; k-- > 0;) {
      add(sizes[k], mb, sizes[k + 1], true, false, false, false);
      if (k > 0) add(mb, sizes[k + 1], sizes[k], false, true, false, false);
    }
  };
  net({obs_dim, hidden, hidden, 4});
  for (int s = 0; s < 3; ++s) net({obs_dim, hidden, hidden, 1});
  auto run = [&] {
    for (Product& p : list)
      nn::gemm(p.d, bf16 ? static_cast<const void*>(p.a16.data()) : p.a32.data(),
               bf16 ? static_cast<const void*>(p.b16.data()) : p.b32.data(), p.c.data(),
               p.bias.data());
  };
  run();
  const uint64_t f0 = nn::gemm_flops();
  const auto t0 = Clock::now();
  while (seconds_since(t0) < seconds) run();
  return double(nn::gemm_flops() - f0) / seconds_since(t0) / 1e9;
}

// Microseconds per inference of `agents` observations, Eigen (as the actors run it) and oneDNN.
std::pair<double, double> inference_us(int obs_dim, int hidden, int agents, nn::Precision p) {
  nn::Mlp<float> net({obs_dim, hidden, hidden, 4});
  copo::Rng rng(3);
  net.init_normc(rng);
  const Mat<float> x = Mat<float>::Random(obs_dim, agents);
  nn::Mlp<float>::Workspace ws;
  net.reserve(ws, agents);
  nn::DnnlMlp fast(net, p);
  float sink = 0;
  auto time = [&](auto&& f) {
    for (int i = 0; i < 20; ++i) f();
    const auto t0 = Clock::now();
    int reps = 0;
    while (seconds_since(t0) < 0.3) {
      f();
      ++reps;
    }
    return seconds_since(t0) / reps * 1e6;
  };
  const double eigen = time([&] { sink += net.infer(x, ws)(0, 0); });
  const double onednn = time([&] { sink += fast.forward(x.data(), agents)[0]; });
  if (sink == 12345.0f) std::printf(" ");
  return {eigen, onednn};
}

// N busy-loop processes at nice 19 for as long as the object lives: another job on the same cores.
class BusyLoad {
 public:
  explicit BusyLoad(int n) {
    for (int k = 0; k < n; ++k) {
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("--load: fork failed");
      if (pid == 0) {
        setpriority(PRIO_PROCESS, 0, 19);
        volatile unsigned long x = 0;
        for (;;) x = x + 1;
      }
      pids_.push_back(pid);
    }
    usleep(200000);  // let the scheduler see them
  }
  ~BusyLoad() {
    for (pid_t p : pids_) kill(p, SIGKILL);
    for (pid_t p : pids_) waitpid(p, nullptr, 0);
  }

 private:
  std::vector<pid_t> pids_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Learner benchmark: one CoPO update on a synthetic batch (prints JSON)"};
  // The training defaults (TrainConfig), unless a flag says otherwise.
  const copo::learner::TrainConfig defaults;
  int env_steps = static_cast<int>(defaults.batch_env_steps()), agents = 40, obs_dim = 92,
      hidden = defaults.hidden;
  int threads = 1, load = 0;
  bool json = false, skip_reference = false;
  std::string precision = defaults.precision, lcf_gradient = defaults.lcf_gradient;
  app.add_option("--env-steps", env_steps, "env steps in the batch")->check(CLI::PositiveNumber);
  app.add_option("--agents", agents, "agents per env step")->check(CLI::PositiveNumber);
  app.add_option("--obs-dim", obs_dim, "observation size including the LCF feature")
      ->check(CLI::PositiveNumber);
  app.add_option("--hidden", hidden, "hidden units")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads,
                 "the learner's threads: 2 or more run the update's tasks on two threads "
                 "(update_threads 2) with threads / 2 per product; 1 runs it on one")
      ->check(CLI::Range(1, 256));
  app.add_option("--precision", precision, "the default configuration's precision: auto|fp32|bf16")
      ->check(CLI::IsMember({"auto", "fp32", "bf16"}));
  app.add_option("--lcf-gradient", lcf_gradient, "the LCF step")
      ->check(CLI::IsMember({"product_of_means", "per_minibatch", "per_sample"}));
  app.add_option("--load", load,
                 "also time the update beside N busy-loop processes at nice 19 (started and "
                 "stopped here)")
      ->check(CLI::Range(0, 64));
  app.add_flag("--skip-reference", skip_reference, "do not time the Eigen reference (slow)");
  app.add_flag("--json", json, "print only JSON (the default output is JSON too)");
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
    c.precision = precision;
    c.lcf_gradient = lcf_gradient;
    c.update_threads = threads >= 2 ? 2 : 1;
    const int gemm_threads = std::max(1, threads / c.update_threads);
    copo::learner::use_gemm_threads(gemm_threads);
    {
      copo::learner::LocalTrainer probe(c);
      if (probe.collector().obs_dim() != obs_dim)
        throw std::runtime_error("--obs-dim must be the roundabout's " +
                                 std::to_string(probe.collector().obs_dim()));
    }
    const nn::Precision p = nn::resolve_precision(precision);
    const UpdateTiming fast = time_update(c, batch);
    UpdateTiming one_thread = fast, loaded;
    if (threads > 1) {
      copo::learner::TrainConfig c1 = c;
      c1.update_threads = 1;
      copo::learner::use_gemm_threads(1);
      one_thread = time_update(c1, batch);
      copo::learner::use_gemm_threads(gemm_threads);
    }
    if (load > 0) {
      BusyLoad busy(load);
      loaded = time_update(c, batch);
    }
    copo::learner::TrainConfig c32 = c;
    c32.precision = "fp32";
    const UpdateTiming fp32 = p == nn::Precision::kFp32 ? fast : time_update(c32, batch);
    UpdateTiming ref;
    if (!skip_reference) {
      copo::learner::TrainConfig ce = c;
      ce.matmul = "eigen";
      ce.precision = "fp32";
      ref = time_update(ce, batch);
    }
    const double peak = matmul_peak(obs_dim, hidden, c.minibatch, p == nn::Precision::kBf16, 1.0);
    const auto [infer_eigen, infer_onednn] = inference_us(obs_dim, hidden, agents, p);
    const int n = batch.size();
    const double achieved = fast.gflop / fast.seconds;
    std::printf(
        "{\"cpu\": \"%s\", \"isa\": \"%s\", \"backend\": \"%s\", \"precision\": \"%s\", "
        "\"lcf_gradient\": \"%s\", \"num_envs\": %d, \"env_steps_per_batch\": %d, "
        "\"minibatch\": %d, \"hidden\": %d, \"load\": %d, \"update_loaded_s\": %.4f, "
        "\"update_1thread_s\": %.4f, "
        "\"threads\": %d, \"update_threads\": %d, \"gemm_threads\": %d, \"samples\": %d, "
        "\"update_s\": %.4f, \"fp32_update_s\": %.4f, "
        "\"reference_update_s\": %.4f, \"speedup\": %.2f, \"speedup_over_onednn_fp32\": %.2f, "
        "\"samples_per_s\": %.0f, \"env_steps_per_s\": %.1f, \"update_gflop\": %.1f, "
        "\"achieved_gflops\": %.1f, \"peak_gflops\": %.1f, \"fraction_of_peak\": %.3f, "
        "\"actor_inference_agents\": %d, \"actor_inference_eigen_us\": %.1f, "
        "\"actor_inference_onednn_us\": %.1f}\n",
        cpu_model().c_str(), nn::cpu_matmul_support().isa.c_str(), fast.backend.c_str(),
        nn::precision_name(p), lcf_gradient.c_str(), c.num_envs, env_steps, c.minibatch, hidden,
        load, loaded.seconds, one_thread.seconds, threads, c.update_threads, gemm_threads, n,
        fast.seconds, fp32.seconds, ref.seconds, ref.seconds > 0 ? ref.seconds / fast.seconds : 0.0,
        fp32.seconds / fast.seconds, n / fast.seconds, env_steps / fast.seconds, fast.gflop,
        achieved, peak, achieved / peak, agents, infer_eigen, infer_onednn);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copo_learner_bench: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
