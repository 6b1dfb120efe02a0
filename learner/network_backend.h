#pragma once
// Where the matrix products of CoPO's update run: the Eigen reference (Mlp, fp32, the learner
// as it was first written) or oneDNN (fp32 or bf16, the default). The update is one algorithm
// over this interface, so both backends compute the same thing; the reference stays bit for bit
// what it was. The backend reads the trainer's networks in place and writes their gradients into
// the networks' grads() (set, not accumulated).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "actor/train_config.h"
#include "common/nn/dnnl_gemm.h"
#include "common/nn/mlp.h"
#include "common/rl/gaussian_policy.h"

namespace copo::learner {

enum class PolicyNet { kCurrent, kOld };

// Writes dL/d(outputs) into d_out for the outputs `out` of batch columns [begin, begin + cols).
using OutputGradient = std::function<void(const Mat<float>& out, int begin, Mat<float>& d_out)>;
// Writes dL/dv into d_v for the predictions `pred` of value net `stream`.
using ValueGradient = std::function<void(int stream, const Vec<float>& pred, Vec<float>& d_v)>;

class NetworkBackend {
 public:
  virtual ~NetworkBackend() = default;
  // "eigen fp32", or "onednn bf16 (avx512_core_bf16: brg:avx512_core_bf16)".
  virtual std::string describe() const = 0;
  virtual bool bf16() const { return false; }
  // The parameters of a network changed (an optimiser step, a restore, a copy).
  virtual void load(PolicyNet net) = 0;
  virtual void load_values() = 0;
  // Policy outputs (2A x n) for x (obs_dim x n), any n.
  virtual Mat<float> forward(PolicyNet net, const Mat<float>& x) = 0;
  // The gradient of a loss of the policy outputs over x, into the net's grads().
  virtual void gradient(PolicyNet net, const Mat<float>& x, const OutputGradient& loss) = 0;
  // Predictions of value nets 0..count-1 for x (critic_dim x n), any n.
  virtual void values_forward(const Mat<float>& x, int count, Vec<float>* out) = 0;
  // The gradients of per-stream value losses over x, into each net's grads().
  virtual void values_gradient(const Mat<float>& x, int count, const ValueGradient& loss) = 0;

  // Whether the policy, the old policy and a part of the value nets may run on different threads
  // at once (each with its own buffers), for CopoTrainer's task-parallel update.
  virtual bool concurrent() const { return false; }
  // values_gradient of nets [first, first + count) only, as their own fused computation (its
  // products differ from the whole set's in grouping only); then load_values(first, count)
  // after their optimiser steps. Needs concurrent().
  virtual void values_gradient(const Mat<float>& x, int first, int count,
                               const ValueGradient& loss);
  virtual void load_values(int first, int count);

  // Gradients over subsets of one batch (the LCF step's minibatches, while the policy nets do not
  // change): retain(net, x) keeps what they need, and retained_gradient(net, cols, count, loss) is
  // then gradient() over columns cols[0..count) of x (loss's begin is 0). The reference gathers
  // the columns and runs gradient(); oneDNN keeps every layer's activations, so that no forward
  // pass is repeated. Valid until the next retain() of the net or a load() of it; x must outlive
  // the gradients (the reference reads it in place).
  virtual void retain(PolicyNet net, const Mat<float>& x);
  virtual void retained_gradient(PolicyNet net, const int* cols, int count,
                                 const OutputGradient& loss);

 private:
  const Mat<float>* retained_x_[2] = {nullptr, nullptr};  // the reference's retain(): per net
  Mat<float> gathered_x_[2];
};

// config.matmul "eigen": the reference; "onednn": precision from config.precision.
std::unique_ptr<NetworkBackend> make_network_backend(const TrainConfig& config,
                                                     nn::Mlp<float>* policy,
                                                     nn::Mlp<float>* old_policy,
                                                     std::vector<nn::Mlp<float>>* values);

}  // namespace copo::learner
