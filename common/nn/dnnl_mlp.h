#pragma once
// The learner's fast path for Mlp<float>: forward and backward through oneDNN matmuls in fp32 or
// bf16 (bf16 inputs and weights, fp32 accumulation and outputs). The network's parameters stay
// the fp32 master copy in the Mlp (Adam updates them there); load() refreshes the matmul weights
// from them. Layouts match Mlp: a batch of B samples is an (features x B) column-major matrix,
// which is a row-major (B x features) matrix to oneDNN, and layer k's weight buffer (out x in,
// column-major) is the row-major (in x out) matrix the product needs. Mlp stays the reference
// implementation (tests check this one against it).
#include <cstdint>
#include <span>
#include <vector>

#include "common/nn/dnnl_gemm.h"
#include "common/nn/mlp.h"

namespace copo::nn {

class DnnlMlp {
 public:
  DnnlMlp(const Mlp<float>& net, Precision precision);
  Precision precision() const { return precision_; }

  // Takes the network's current parameters (converted to bf16 in bf16 mode). The Mlp must
  // outlive this object and keep its buffers (they are read in place).
  void load(const Mlp<float>& net);

  // Outputs (output_size x B, column-major) of x (input_size x B, column-major), valid until the
  // next forward(). x is copied: it need not outlive the call.
  const float* forward(const float* x, int batch);

  // dL/dparams of the last forward() given dL/dy (output_size x B), written into grads (the
  // Mlp's layout), or added to it when accumulate is set.
  void backward(const float* dy, std::span<float> grads, bool accumulate = false);

  // A whole batch's activations (every matmul's input as it takes it, every layer's output), kept
  // so that backward() can run later on any subset of its samples without another forward pass.
  struct Activations {
    int batch = 0;
    std::vector<std::vector<float>> out, in32;
    std::vector<std::vector<uint16_t>> in16;
  };
  // Copies the last forward()'s activations to samples [offset, offset + its batch) of `store`,
  // which holds `total` samples.
  void save_activations(Activations& store, int offset, int total) const;
  // Makes samples cols[0..count) of `store` the last forward, as if forward() had run on them;
  // returns their outputs (output_size x count).
  const float* use_activations(const Activations& store, const int* cols, int count);

 private:
  struct Layer {
    int in, out;
    size_t w, b;  // parameter offsets
  };
  Precision precision_;
  std::vector<Layer> layers_;
  const float* params_ = nullptr;
  std::vector<uint16_t> weights16_;  // bf16 weights, same offsets as the parameters
  int batch_ = 0;
  // Per layer k: its fp32 output, and its input as the matmul takes it (fp32 or bf16).
  std::vector<std::vector<float>> out_, in32_;
  std::vector<std::vector<uint16_t>> in16_;
  std::vector<float> delta_, delta_next_, bias_grad_;
  std::vector<uint16_t> delta16_, delta_next16_;
};

// The three value networks of CoPO (same sizes {in, H, H, 1}) as one computation: one matmul over
// their concatenated first layers, then each net's later layers. The nets keep separate parameter
// buffers and optimisers; count < 3 runs only the first `count` nets (IPO trains one).
class FusedValueNets {
 public:
  FusedValueNets(const std::vector<const Mlp<float>*>& nets, Precision precision);
  int size() const { return static_cast<int>(nets_.size()); }

  // Takes the nets' current parameters (packed, and converted in bf16 mode).
  void load(const std::vector<const Mlp<float>*>& nets);

  // Values of the first `count` nets for x (input_size x B): count rows of B values each
  // (value of net s for sample j at [s * B + j]), valid until the next forward().
  const float* forward(const float* x, int batch, int count);

  // dL/dparams of the last forward() given dL/dv (count rows of B), written into each net's
  // grads (or added when accumulate is set).
  void backward(const float* dv, const std::vector<std::span<float>>& grads,
                bool accumulate = false);

 private:
  Precision precision_;
  std::vector<const Mlp<float>*> nets_;
  int in_ = 0, hidden_ = 0, batch_ = 0, count_ = 0;
  // Packed first layer: (in x count*H) row-major weights, count*H biases.
  std::vector<float> w1_, b1_;
  std::vector<uint16_t> w1_16_, w2_16_, w3_16_;  // bf16: first layer packed, then per net
  std::vector<float> x32_, h1_, h2_, v_, delta2_, delta1_, bias_grad_;
  std::vector<uint16_t> x16_, h1_16_, h2_16_, dv16_, delta2_16_, delta1_16_;
};

}  // namespace copo::nn
