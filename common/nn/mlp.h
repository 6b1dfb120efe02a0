#pragma once
// A multi-layer perceptron with tanh hidden layers and a linear output, forward over a batch and
// hand-written backprop. All parameters live in one contiguous buffer (weights then bias, layer
// by layer) with named views, so that weights can be sent over the wire or checkpointed as one
// array; gradients use a second buffer of the same layout. Samples are columns: a batch of B
// inputs is an (in x B) matrix, so every layer is one GEMM. The scalar type is a parameter so
// that tests can check gradients in double while training runs in float.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/random.h"

namespace copo::nn {

template <typename Scalar>
class Mlp {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixMap = Eigen::Map<Matrix>;
  using ConstMatrixMap = Eigen::Map<const Matrix>;
  using VectorMap = Eigen::Map<Vector>;
  using ConstVectorMap = Eigen::Map<const Vector>;

  // Activations of one forward pass, kept for the backward pass; reused between calls so that
  // steady-state inference does not allocate.
  struct Workspace {
    std::vector<Matrix> activations;  // [0] = input, [k] = output of layer k
    Matrix delta, delta_next;
  };

  // sizes = {inputs, hidden..., outputs}; at least one layer.
  explicit Mlp(std::vector<int> sizes) : sizes_(std::move(sizes)) {
    if (sizes_.size() < 2) throw std::invalid_argument("Mlp needs at least input and output sizes");
    size_t offset = 0;
    for (size_t k = 0; k + 1 < sizes_.size(); ++k) {
      if (sizes_[k] <= 0 || sizes_[k + 1] <= 0)
        throw std::invalid_argument("Mlp layer sizes must be positive");
      layers_.push_back(
          {sizes_[k], sizes_[k + 1], offset, offset + size_t(sizes_[k]) * sizes_[k + 1]});
      offset += size_t(sizes_[k]) * sizes_[k + 1] + sizes_[k + 1];
    }
    params_.assign(offset, Scalar(0));
    grads_.assign(offset, Scalar(0));
  }

  int num_layers() const { return static_cast<int>(layers_.size()); }
  int input_size() const { return sizes_.front(); }
  int output_size() const { return sizes_.back(); }
  const std::vector<int>& sizes() const { return sizes_; }
  size_t num_params() const { return params_.size(); }

  std::span<Scalar> params() { return params_; }
  std::span<const Scalar> params() const { return params_; }
  std::span<Scalar> grads() { return grads_; }
  std::span<const Scalar> grads() const { return grads_; }
  void zero_grad() { std::fill(grads_.begin(), grads_.end(), Scalar(0)); }

  // Named views: layer k's weight (out x in) and bias (out).
  MatrixMap weight(int k) { return {params_.data() + layers_[k].w, layers_[k].out, layers_[k].in}; }
  ConstMatrixMap weight(int k) const {
    return {params_.data() + layers_[k].w, layers_[k].out, layers_[k].in};
  }
  VectorMap bias(int k) { return {params_.data() + layers_[k].b, layers_[k].out}; }
  ConstVectorMap bias(int k) const { return {params_.data() + layers_[k].b, layers_[k].out}; }
  MatrixMap weight_grad(int k) {
    return {grads_.data() + layers_[k].w, layers_[k].out, layers_[k].in};
  }
  VectorMap bias_grad(int k) { return {grads_.data() + layers_[k].b, layers_[k].out}; }
  // "layer0.weight", "layer0.bias", ...: the parameter names in buffer order.
  std::vector<std::string> param_names() const {
    std::vector<std::string> names;
    for (int k = 0; k < num_layers(); ++k) {
      names.push_back("layer" + std::to_string(k) + ".weight");
      names.push_back("layer" + std::to_string(k) + ".bias");
    }
    return names;
  }

  // normc initialisation: Gaussian weights, each output unit's weight vector scaled to norm
  // `hidden_std` (hidden layers) or `output_std` (the last layer); zero biases.
  void init_normc(Rng& rng, double hidden_std = 1.0, double output_std = 0.01) {
    for (int k = 0; k < num_layers(); ++k) {
      MatrixMap w = weight(k);
      for (int i = 0; i < w.rows(); ++i) {
        double norm2 = 0.0;
        for (int j = 0; j < w.cols(); ++j) {
          const double g = rng.normal();
          w(i, j) = static_cast<Scalar>(g);
          norm2 += g * g;
        }
        const double scale = (k + 1 == num_layers() ? output_std : hidden_std) / std::sqrt(norm2);
        w.row(i) *= static_cast<Scalar>(scale);
      }
      bias(k).setZero();
    }
  }

  // y = f(x) for a batch (input_size x B); the result lives in ws until the next forward.
  const Matrix& forward(const Eigen::Ref<const Matrix>& x, Workspace& ws) const {
    if (x.rows() != input_size())
      throw std::invalid_argument("Mlp::forward: input has " + std::to_string(x.rows()) +
                                  " rows, expected " + std::to_string(input_size()));
    ws.activations.resize(layers_.size() + 1);
    ws.activations[0] = x;
    for (int k = 0; k < num_layers(); ++k) {
      Matrix& out = ws.activations[k + 1];
      out.resize(layers_[k].out, x.cols());
      out.noalias() = weight(k) * ws.activations[k];
      out.colwise() += bias(k);
      if (k + 1 < num_layers()) out = out.array().tanh();
    }
    return ws.activations.back();
  }

  // Sizes `ws` for inference on up to `max_batch` samples, so that infer() does not allocate.
  void reserve(Workspace& ws, int max_batch) const {
    ws.activations.resize(layers_.size() + 1);
    for (int k = 0; k < num_layers(); ++k) ws.activations[k + 1].resize(layers_[k].out, max_batch);
  }
  int reserved(const Workspace& ws) const {
    return ws.activations.size() == layers_.size() + 1
               ? static_cast<int>(ws.activations.back().cols())
               : 0;
  }

  // Batched inference for actors: no allocation once reserve() has sized the workspace (for
  // larger batches it grows the workspace first). Returns the first x.cols() output columns.
  auto infer(const Eigen::Ref<const Matrix>& x, Workspace& ws) const {
    if (x.rows() != input_size())
      throw std::invalid_argument("Mlp::infer: input has " + std::to_string(x.rows()) +
                                  " rows, expected " + std::to_string(input_size()));
    const int n = static_cast<int>(x.cols());
    if (reserved(ws) < n) reserve(ws, std::max(n, 2 * reserved(ws)));
    for (int k = 0; k < num_layers(); ++k) {
      auto out = ws.activations[k + 1].leftCols(n);
      if (k == 0)
        out.noalias() = weight(0) * x;
      else
        out.noalias() = weight(k) * ws.activations[k].leftCols(n);
      out.colwise() += bias(k);
      if (k + 1 < num_layers()) out = out.array().tanh();
    }
    return ws.activations.back().leftCols(n);
  }

  // Accumulates dL/dparams into grads() given dL/dy (output_size x B) of the last forward().
  // When dx is given it receives dL/dx.
  void backward(const Eigen::Ref<const Matrix>& dy, Workspace& ws, Matrix* dx = nullptr) {
    ws.delta = dy;
    for (int k = num_layers() - 1; k >= 0; --k) {
      const Matrix& in = ws.activations[k];
      weight_grad(k).noalias() += ws.delta * in.transpose();
      bias_grad(k) += ws.delta.rowwise().sum();
      if (k > 0 || dx) {
        ws.delta_next.resize(layers_[k].in, ws.delta.cols());
        ws.delta_next.noalias() = weight(k).transpose() * ws.delta;
        // Through the tanh of the layer below: d tanh = 1 - tanh^2.
        if (k > 0) ws.delta_next.array() *= Scalar(1) - in.array().square();
        std::swap(ws.delta, ws.delta_next);
      }
    }
    if (dx) *dx = ws.delta;
  }

 private:
  struct Layer {
    int in, out;
    size_t w, b;  // offsets into the buffers
  };
  std::vector<int> sizes_;
  std::vector<Layer> layers_;
  std::vector<Scalar> params_, grads_;
};

}  // namespace copo::nn
