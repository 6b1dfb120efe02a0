#pragma once
// The elementwise passes around the learner's matrix products: fp32 -> bf16 conversion, the tanh
// derivative, bias gradients and Adam. Each is compiled for AVX-512, AVX2 and baseline x86-64
// and picked at load time (GCC / clang target_clones), so a portable build runs them at the
// CPU's vector width.
#include <cstddef>
#include <cstdint>

namespace copo::nn {

// Round to nearest even, as oneDNN and the hardware convert (NaN stays NaN).
void to_bf16(const float* src, uint16_t* dst, size_t n);
// Rows of a row-major (rows x cols) matrix with leading dimension ld to a packed bf16 copy with
// leading dimension dst_ld.
void to_bf16_rows(const float* src, size_t ld, size_t rows, size_t cols, uint16_t* dst,
                  size_t dst_ld);
// delta *= 1 - h^2 elementwise over rows x cols (row-major, with their own leading dimensions),
// and, when out is not null, the result as bf16 into out (leading dimension out_ld).
void tanh_backward(float* delta, size_t delta_ld, const float* h, size_t h_ld, size_t rows,
                   size_t cols, uint16_t* out, size_t out_ld);
// bias_grad[j] = sum over rows of delta(row, j) (row-major, leading dimension ld).
void column_sums(const float* delta, size_t ld, size_t rows, size_t cols, float* bias_grad);

// True when every value is finite.
bool all_finite(const float* x, size_t n);

// One Adam step over n parameters: m, v in double (checkpointed), bias corrections c1 and c2
// precomputed for this step.
void adam_update(float* params, const float* grads, double* m, double* v, size_t n, double lr,
                 double beta1, double beta2, double c1, double c2, double eps);

}  // namespace copo::nn
