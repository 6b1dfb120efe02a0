#pragma once
// Adam over one flat parameter buffer (several networks' buffers can be stepped by one Adam
// each, or concatenated). State is plain vectors so that it can be checkpointed.
#include <cmath>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "common/nn/vector_kernels.h"

namespace copo::nn {

template <typename Scalar>
class Adam {
 public:
  struct Options {
    double lr = 3e-4;
    double beta1 = 0.9;
    double beta2 = 0.999;
    double eps = 1e-8;
  };
  Adam(size_t n, Options options) : options_(options), m_(n, 0.0), v_(n, 0.0) {}

  // params -= lr * m_hat / (sqrt(v_hat) + eps), with bias-corrected moments.
  void step(std::span<Scalar> params, std::span<const Scalar> grads) {
    if (params.size() != m_.size() || grads.size() != m_.size())
      throw std::invalid_argument("Adam::step: buffer size does not match the optimiser state");
    ++t_;
    const double b1 = options_.beta1, b2 = options_.beta2;
    const double c1 = 1.0 - std::pow(b1, static_cast<double>(t_));
    const double c2 = 1.0 - std::pow(b2, static_cast<double>(t_));
    const double lr = options_.lr;
    if constexpr (std::is_same_v<Scalar, float>) {
      // The same formula at the CPU's vector width (the learner steps ~360 k parameters per
      // minibatch).
      adam_update(params.data(), grads.data(), m_.data(), v_.data(), m_.size(), lr, b1, b2, c1, c2,
                  options_.eps);
      return;
    }
    for (size_t i = 0; i < m_.size(); ++i) {
      const double g = grads[i];
      m_[i] = b1 * m_[i] + (1.0 - b1) * g;
      v_[i] = b2 * v_[i] + (1.0 - b2) * g * g;
      params[i] -= static_cast<Scalar>(lr * (m_[i] / c1) / (std::sqrt(v_[i] / c2) + options_.eps));
    }
  }

  long steps() const { return t_; }
  const std::vector<double>& first_moment() const { return m_; }
  const std::vector<double>& second_moment() const { return v_; }
  // Restores checkpointed state (sizes must match).
  void restore(long steps, std::vector<double> m, std::vector<double> v) {
    if (m.size() != m_.size() || v.size() != v_.size())
      throw std::invalid_argument("Adam::restore: state size does not match");
    t_ = steps;
    m_ = std::move(m);
    v_ = std::move(v);
  }
  Options& options() { return options_; }

 private:
  Options options_;
  std::vector<double> m_, v_;
  long t_ = 0;
};

}  // namespace copo::nn
