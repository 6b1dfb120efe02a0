#include "common/nn/vector_kernels.h"

#include <cmath>
#include <cstring>

#include "common/nn/kernel_clones.h"

namespace copo::nn {
namespace {

inline uint16_t bf16_of(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  // NaN: keep it a (quiet) NaN instead of rounding it into infinity.
  if ((u & 0x7fffffffu) > 0x7f800000u) return static_cast<uint16_t>((u >> 16) | 0x40u);
  u += 0x7fffu + ((u >> 16) & 1u);
  return static_cast<uint16_t>(u >> 16);
}

}  // namespace

COPO_CLONES void to_bf16(const float* __restrict src, uint16_t* __restrict dst, size_t n) {
  for (size_t i = 0; i < n; ++i) dst[i] = bf16_of(src[i]);
}

COPO_CLONES void to_bf16_rows(const float* __restrict src, size_t ld, size_t rows, size_t cols,
                              uint16_t* __restrict dst, size_t dst_ld) {
  for (size_t r = 0; r < rows; ++r) {
    const float* s = src + r * ld;
    uint16_t* d = dst + r * dst_ld;
    for (size_t c = 0; c < cols; ++c) d[c] = bf16_of(s[c]);
  }
}

COPO_CLONES void tanh_backward(float* __restrict delta, size_t delta_ld, const float* __restrict h,
                               size_t h_ld, size_t rows, size_t cols, uint16_t* __restrict out,
                               size_t out_ld) {
  for (size_t r = 0; r < rows; ++r) {
    float* d = delta + r * delta_ld;
    const float* y = h + r * h_ld;
    for (size_t c = 0; c < cols; ++c) d[c] *= 1.0f - y[c] * y[c];
    if (out) {
      uint16_t* o = out + r * out_ld;
      for (size_t c = 0; c < cols; ++c) o[c] = bf16_of(d[c]);
    }
  }
}

COPO_CLONES void column_sums(const float* __restrict delta, size_t ld, size_t rows, size_t cols,
                             float* __restrict bias_grad) {
  for (size_t c = 0; c < cols; ++c) bias_grad[c] = 0.0f;
  for (size_t r = 0; r < rows; ++r) {
    const float* d = delta + r * ld;
    for (size_t c = 0; c < cols; ++c) bias_grad[c] += d[c];
  }
}

COPO_CLONES bool all_finite(const float* __restrict x, size_t n) {
  // Exponent bits all ones: infinity or NaN. Branch-free, so the loop vectorises.
  uint32_t bad = 0;
  for (size_t i = 0; i < n; ++i) {
    uint32_t u;
    std::memcpy(&u, &x[i], 4);
    bad |= static_cast<uint32_t>((u & 0x7f800000u) == 0x7f800000u);
  }
  return bad == 0;
}

}  // namespace copo::nn
