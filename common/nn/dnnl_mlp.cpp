#include "common/nn/dnnl_mlp.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/nn/vector_kernels.h"

namespace copo::nn {
namespace {

template <typename T>
void fit(std::vector<T>& v, size_t n) {
  if (v.size() < n) v.resize(n);
}

// grads[0..n) = src, or += src.
void store(float* grads, const float* src, size_t n, bool accumulate) {
  if (accumulate)
    for (size_t i = 0; i < n; ++i) grads[i] += src[i];
  else
    std::copy(src, src + n, grads);
}

GemmDesc with(GemmDesc d, bool bf16, bool bias = false, bool tanh = false,
              bool accumulate = false) {
  d.bf16 = bf16;
  d.bias = bias;
  d.tanh = tanh;
  d.accumulate = accumulate;
  return d;
}

}  // namespace

DnnlMlp::DnnlMlp(const Mlp<float>& net, Precision precision) : precision_(precision) {
  size_t offset = 0;
  for (int k = 0; k < net.num_layers(); ++k) {
    const int in = net.sizes()[k], out = net.sizes()[k + 1];
    layers_.push_back({in, out, offset, offset + size_t(in) * out});
    offset += size_t(in) * out + out;
  }
  out_.resize(layers_.size());
  in32_.resize(1);
  in16_.resize(layers_.size());
  load(net);
}

void DnnlMlp::load(const Mlp<float>& net) {
  if (net.num_layers() != static_cast<int>(layers_.size()))
    throw std::invalid_argument("DnnlMlp::load: another network shape");
  params_ = net.params().data();
  if (precision_ == Precision::kBf16) {
    weights16_.resize(net.num_params());
    for (const Layer& l : layers_)
      to_bf16(params_ + l.w, weights16_.data() + l.w, size_t(l.in) * l.out);
  }
}

const float* DnnlMlp::forward(const float* x, int batch) {
  if (batch <= 0) throw std::invalid_argument("DnnlMlp::forward: empty batch");
  batch_ = batch;
  const bool bf16 = precision_ == Precision::kBf16;
  const size_t b = static_cast<size_t>(batch);
  if (bf16) {
    fit(in16_[0], b * layers_[0].in);
    to_bf16(x, in16_[0].data(), b * layers_[0].in);
  } else {
    fit(in32_[0], b * layers_[0].in);
    std::copy(x, x + b * layers_[0].in, in32_[0].data());
  }
  for (size_t k = 0; k < layers_.size(); ++k) {
    const Layer& l = layers_[k];
    const bool hidden = k + 1 < layers_.size();
    fit(out_[k], b * l.out);
    const void* a = bf16 ? static_cast<const void*>(in16_[k].data())
                         : (k == 0 ? in32_[0].data() : out_[k - 1].data());
    const void* w = bf16 ? static_cast<const void*>(weights16_.data() + l.w) : params_ + l.w;
    gemm(with(gemm_desc(batch, l.in, l.out, l.in, false, l.out, false, l.out), bf16, true, hidden),
         a, w, out_[k].data(), params_ + l.b);
    if (bf16 && hidden) {
      fit(in16_[k + 1], b * l.out);
      to_bf16(out_[k].data(), in16_[k + 1].data(), b * l.out);
    }
  }
  return out_.back().data();
}

void DnnlMlp::backward(const float* dy, std::span<float> grads, bool accumulate) {
  if (batch_ == 0) throw std::logic_error("DnnlMlp::backward before forward");
  const bool bf16 = precision_ == Precision::kBf16;
  const size_t b = static_cast<size_t>(batch_);
  const Layer& last = layers_.back();
  fit(delta_, b * last.out);
  std::copy(dy, dy + b * last.out, delta_.data());
  if (bf16) {
    fit(delta16_, b * last.out);
    to_bf16(delta_.data(), delta16_.data(), b * last.out);
  }
  for (int k = static_cast<int>(layers_.size()) - 1; k >= 0; --k) {
    const Layer& l = layers_[k];
    const void* in = bf16 ? static_cast<const void*>(in16_[k].data())
                          : (k == 0 ? in32_[0].data() : out_[k - 1].data());
    const void* d = bf16 ? static_cast<const void*>(delta16_.data()) : delta_.data();
    // dW^T (in x out) = input^T (in x B) . delta (B x out).
    gemm(with(gemm_desc(l.in, batch_, l.out, l.in, true, l.out, false, l.out), bf16, false, false,
              accumulate),
         in, d, grads.data() + l.w);
    fit(bias_grad_, l.out);
    column_sums(delta_.data(), l.out, b, l.out, bias_grad_.data());
    store(grads.data() + l.b, bias_grad_.data(), l.out, accumulate);
    if (k == 0) break;
    // delta_next (B x in) = delta (B x out) . W (out x in), then through the tanh below.
    fit(delta_next_, b * l.in);
    const void* w = bf16 ? static_cast<const void*>(weights16_.data() + l.w) : params_ + l.w;
    gemm(with(gemm_desc(batch_, l.out, l.in, l.out, false, l.out, true, l.in), bf16), d, w,
         delta_next_.data());
    if (bf16) fit(delta_next16_, b * l.in);
    tanh_backward(delta_next_.data(), l.in, out_[k - 1].data(), l.in, b, l.in,
                  bf16 ? delta_next16_.data() : nullptr, l.in);
    std::swap(delta_, delta_next_);
    std::swap(delta16_, delta_next16_);
  }
}

namespace {

// Rows [0, rows) of `src` (width values each) to rows [offset, offset + rows) of `dst`, which
// holds `total` rows.
template <typename T>
void copy_rows_to(const std::vector<T>& src, size_t width, int rows, std::vector<T>& dst,
                  int offset, int total) {
  dst.resize(width * size_t(total));
  std::copy(src.begin(), src.begin() + width * size_t(rows), dst.begin() + width * size_t(offset));
}

// Rows cols[0..count) of `src` (width values each) to rows [0, count) of `dst`.
template <typename T>
void gather_rows(const std::vector<T>& src, size_t width, const int* cols, int count,
                 std::vector<T>& dst) {
  fit(dst, width * size_t(count));
  for (int j = 0; j < count; ++j)
    std::copy(src.begin() + width * size_t(cols[j]), src.begin() + width * size_t(cols[j] + 1),
              dst.begin() + width * size_t(j));
}

}  // namespace

void DnnlMlp::save_activations(Activations& store, int offset, int total) const {
  if (batch_ == 0) throw std::logic_error("DnnlMlp::save_activations before forward");
  if (offset < 0 || offset + batch_ > total)
    throw std::invalid_argument("DnnlMlp::save_activations: samples out of the store");
  const bool bf16 = precision_ == Precision::kBf16;
  store.batch = total;
  store.out.resize(layers_.size());
  for (size_t k = 0; k < layers_.size(); ++k)
    copy_rows_to(out_[k], layers_[k].out, batch_, store.out[k], offset, total);
  if (bf16) {
    store.in16.resize(layers_.size());
    for (size_t k = 0; k < layers_.size(); ++k)
      copy_rows_to(in16_[k], layers_[k].in, batch_, store.in16[k], offset, total);
  } else {
    store.in32.resize(1);
    copy_rows_to(in32_[0], layers_[0].in, batch_, store.in32[0], offset, total);
  }
}

const float* DnnlMlp::use_activations(const Activations& store, const int* cols, int count) {
  if (count <= 0) throw std::invalid_argument("DnnlMlp::use_activations: no samples");
  for (int j = 0; j < count; ++j)
    if (cols[j] < 0 || cols[j] >= store.batch)
      throw std::out_of_range("DnnlMlp::use_activations: sample " + std::to_string(cols[j]) +
                              " of " + std::to_string(store.batch));
  const bool bf16 = precision_ == Precision::kBf16;
  if (store.out.size() != layers_.size() || (bf16 ? store.in16.size() : store.in32.size()) == 0)
    throw std::logic_error("DnnlMlp::use_activations: the store is not of this network");
  batch_ = count;
  for (size_t k = 0; k < layers_.size(); ++k)
    gather_rows(store.out[k], layers_[k].out, cols, count, out_[k]);
  if (bf16)
    for (size_t k = 0; k < layers_.size(); ++k)
      gather_rows(store.in16[k], layers_[k].in, cols, count, in16_[k]);
  else
    gather_rows(store.in32[0], layers_[0].in, cols, count, in32_[0]);
  return out_.back().data();
}

FusedValueNets::FusedValueNets(const std::vector<const Mlp<float>*>& nets, Precision precision)
    : precision_(precision) {
  if (nets.empty()) throw std::invalid_argument("FusedValueNets: no networks");
  for (const Mlp<float>* n : nets)
    if (n->sizes().size() != 4 || n->sizes() != nets[0]->sizes() || n->output_size() != 1)
      throw std::invalid_argument("FusedValueNets: the nets must all be {in, H, H, 1}");
  in_ = nets[0]->sizes()[0];
  hidden_ = nets[0]->sizes()[1];
  if (nets[0]->sizes()[2] != hidden_)
    throw std::invalid_argument("FusedValueNets: both hidden layers must have the same width");
  load(nets);
}

void FusedValueNets::load(const std::vector<const Mlp<float>*>& nets) {
  if (!nets_.empty() && nets.size() != nets_.size())
    throw std::invalid_argument("FusedValueNets::load: another number of networks");
  nets_ = nets;
  const size_t c = nets.size(), h = hidden_, in = in_;
  w1_.resize(in * c * h);
  b1_.resize(c * h);
  for (size_t s = 0; s < c; ++s) {
    const float* p = nets[s]->params().data();
    for (size_t i = 0; i < in; ++i) std::copy(p + i * h, p + (i + 1) * h, &w1_[i * c * h + s * h]);
    std::copy(p + in * h, p + in * h + h, &b1_[s * h]);
  }
  if (precision_ == Precision::kBf16) {
    w1_16_.resize(w1_.size());
    to_bf16(w1_.data(), w1_16_.data(), w1_.size());
    w2_16_.resize(c * h * h);
    w3_16_.resize(c * h);
    const size_t w2 = in * h + h, w3 = w2 + h * h + h;
    for (size_t s = 0; s < c; ++s) {
      const float* p = nets[s]->params().data();
      to_bf16(p + w2, &w2_16_[s * h * h], h * h);
      to_bf16(p + w3, &w3_16_[s * h], h);
    }
  }
}

const float* FusedValueNets::forward(const float* x, int batch, int count) {
  if (batch <= 0) throw std::invalid_argument("FusedValueNets::forward: empty batch");
  if (count < 1 || count > size())
    throw std::invalid_argument("FusedValueNets::forward: count " + std::to_string(count) +
                                " out of range");
  batch_ = batch;
  count_ = count;
  const bool bf16 = precision_ == Precision::kBf16;
  const int h = hidden_, ch = count * hidden_, all = size() * hidden_;
  const size_t b = static_cast<size_t>(batch), hh = static_cast<size_t>(h);
  const size_t w2 = size_t(in_) * h + h, b2 = w2 + hh * h, w3 = b2 + h, b3 = w3 + h;
  if (bf16) {
    fit(x16_, b * in_);
    to_bf16(x, x16_.data(), b * in_);
  } else {
    fit(x32_, b * in_);
    std::copy(x, x + b * in_, x32_.data());
  }
  // First layers of all nets at once: (B x in) . (in x count*H), row stride of the packed
  // weights all*H.
  fit(h1_, b * ch);
  gemm(with(gemm_desc(batch, in_, ch, in_, false, all, false, ch), bf16, true, true),
       bf16 ? static_cast<const void*>(x16_.data()) : x32_.data(),
       bf16 ? static_cast<const void*>(w1_16_.data()) : w1_.data(), h1_.data(), b1_.data());
  if (bf16) {
    // bf16 copies per net, contiguous (B x H): the later products then read unit-stride rows.
    fit(h1_16_, b * ch);
    for (int s = 0; s < count; ++s)
      to_bf16_rows(h1_.data() + s * hh, ch, b, hh, h1_16_.data() + s * b * hh, hh);
  }
  fit(h2_, b * ch);
  fit(v_, b * count);
  if (bf16) fit(h2_16_, b * ch);
  for (int s = 0; s < count; ++s) {
    const float* p = nets_[s]->params().data();
    const void* a = bf16 ? static_cast<const void*>(h1_16_.data() + s * b * hh)
                         : static_cast<const void*>(h1_.data() + s * hh);
    const int64_t lda = bf16 ? h : ch;
    gemm(with(gemm_desc(batch, h, h, lda, false, h, false, h), bf16, true, true), a,
         bf16 ? static_cast<const void*>(&w2_16_[s * hh * hh]) : p + w2, h2_.data() + s * b * hh,
         p + b2);
    if (bf16) to_bf16(h2_.data() + s * b * hh, h2_16_.data() + s * b * hh, b * hh);
    gemm(with(gemm_desc(batch, h, 1, h, false, 1, false, 1), bf16, true),
         bf16 ? static_cast<const void*>(h2_16_.data() + s * b * hh) : h2_.data() + s * b * hh,
         bf16 ? static_cast<const void*>(&w3_16_[s * hh]) : p + w3, v_.data() + s * b, p + b3);
  }
  return v_.data();
}

void FusedValueNets::backward(const float* dv, const std::vector<std::span<float>>& grads,
                              bool accumulate) {
  if (batch_ == 0) throw std::logic_error("FusedValueNets::backward before forward");
  if (static_cast<int>(grads.size()) < count_)
    throw std::invalid_argument("FusedValueNets::backward: fewer gradient buffers than nets");
  const bool bf16 = precision_ == Precision::kBf16;
  const int h = hidden_, ch = count_ * hidden_;
  const size_t b = static_cast<size_t>(batch_), hh = static_cast<size_t>(h);
  const size_t w2 = size_t(in_) * h + h, b2 = w2 + hh * h, w3 = b2 + h, b3 = w3 + h;
  if (bf16) {
    fit(dv16_, b * count_);
    to_bf16(dv, dv16_.data(), b * count_);
  }
  fit(delta2_, b * hh);
  fit(delta1_, b * hh);
  fit(bias_grad_, hh);
  if (bf16) {
    fit(delta2_16_, b * hh);
    fit(delta1_16_, b * hh);
  }
  for (int s = 0; s < count_; ++s) {
    const float* p = nets_[s]->params().data();
    float* g = grads[s].data();
    const float* h2 = h2_.data() + s * b * hh;
    const void* h2_in = bf16 ? static_cast<const void*>(h2_16_.data() + s * b * hh) : h2;
    const void* dvs = bf16 ? static_cast<const void*>(dv16_.data() + s * b) : dv + s * b;
    // Output layer: dW3^T (H x 1) = h2^T . dv; delta2 (B x H) = dv . W3 (1 x H).
    gemm(with(gemm_desc(h, batch_, 1, h, true, 1, false, 1), bf16, false, false, accumulate), h2_in,
         dvs, g + w3);
    float db3 = 0.0f;
    for (size_t j = 0; j < b; ++j) db3 += dv[s * b + j];
    store(g + b3, &db3, 1, accumulate);
    gemm(with(gemm_desc(batch_, 1, h, 1, false, 1, true, h), bf16), dvs,
         bf16 ? static_cast<const void*>(&w3_16_[s * hh]) : p + w3, delta2_.data());
    tanh_backward(delta2_.data(), hh, h2, hh, b, hh, bf16 ? delta2_16_.data() : nullptr, hh);
    const void* d2 = bf16 ? static_cast<const void*>(delta2_16_.data()) : delta2_.data();
    // Second layer: dW2^T = h1^T . delta2; delta1 = delta2 . W2.
    const void* h1_in = bf16 ? static_cast<const void*>(h1_16_.data() + s * b * hh)
                             : static_cast<const void*>(h1_.data() + s * hh);
    const int64_t ld1 = bf16 ? h : ch;
    gemm(with(gemm_desc(h, batch_, h, ld1, true, h, false, h), bf16, false, false, accumulate),
         h1_in, d2, g + w2);
    column_sums(delta2_.data(), hh, b, hh, bias_grad_.data());
    store(g + b2, bias_grad_.data(), hh, accumulate);
    gemm(with(gemm_desc(batch_, h, h, h, false, h, true, h), bf16), d2,
         bf16 ? static_cast<const void*>(&w2_16_[s * hh * hh]) : p + w2, delta1_.data());
    tanh_backward(delta1_.data(), hh, h1_.data() + s * hh, ch, b, hh,
                  bf16 ? delta1_16_.data() : nullptr, hh);
    // First layer: dW1^T (in x H) = x^T . delta1.
    gemm(with(gemm_desc(in_, batch_, h, in_, true, h, false, h), bf16, false, false, accumulate),
         bf16 ? static_cast<const void*>(x16_.data()) : x32_.data(),
         bf16 ? static_cast<const void*>(delta1_16_.data()) : delta1_.data(), g);
    column_sums(delta1_.data(), hh, b, hh, bias_grad_.data());
    store(g + size_t(in_) * h, bias_grad_.data(), hh, accumulate);
  }
}

}  // namespace copo::nn
