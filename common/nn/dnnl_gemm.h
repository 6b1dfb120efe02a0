#pragma once
// Matrix products through oneDNN's matmul primitive: C = A B (+ bias) (then tanh) (+ C), for
// any strides, optionally batched, with A and B in fp32 or bf16 (C and the accumulation always
// fp32). oneDNN picks its kernel (AMX, AVX512-BF16, AVX-512, AVX2) from CPUID at run time, so a
// portable binary gets the fast path on every CPU. A primitive is created once per distinct
// description and reused.
#include <array>
#include <cstdint>
#include <string>

namespace copo::nn {

enum class Precision { kFp32, kBf16 };
const char* precision_name(Precision p);

// What oneDNN sees of this CPU: its ISA name ("avx512_core_amx", "avx512_core_bf16", ...) and
// whether bf16 matmuls run natively (AMX-BF16 or AVX512-BF16) rather than emulated.
struct CpuMatmulSupport {
  std::string isa;
  bool native_bf16 = false;
};
CpuMatmulSupport cpu_matmul_support();

// "auto" (bf16 where native_bf16, else fp32), "fp32" or "bf16"; throws std::invalid_argument
// for anything else.
Precision resolve_precision(const std::string& name);

// One product of `batch` (m x k) by (k x n) matrices. Strides are in elements, ordered
// {batch, row, column}; the batch stride is ignored when batch == 1.
struct GemmDesc {
  int batch = 1, m = 0, k = 0, n = 0;
  std::array<int64_t, 3> a_strides{0, 0, 1}, b_strides{0, 0, 1}, c_strides{0, 0, 1};
  bool bf16 = false;        // A and B hold bf16 (uint16_t) values
  bool bias = false;        // + bias (fp32, n values per batch entry, batch entries n apart)
  bool tanh = false;        // C = tanh(A B + bias)
  bool accumulate = false;  // C += A B
  bool operator<(const GemmDesc& o) const;
};

// Row-major helpers: an (rows x cols) matrix with leading dimension ld, or its transpose.
GemmDesc gemm_desc(int m, int k, int n, int64_t lda, bool a_transposed, int64_t ldb,
                   bool b_transposed, int64_t ldc);

// Runs the product; a and b point to float or uint16_t (bf16) data as desc.bf16 says.
void gemm(const GemmDesc& desc, const void* a, const void* b, float* c,
          const float* bias = nullptr);
// The name of the kernel oneDNN chose for desc (e.g. "brg:avx512_core_bf16").
std::string gemm_kernel(const GemmDesc& desc);
// Floating-point operations (2 m k n per product) run through gemm() so far, by any thread.
uint64_t gemm_flops();
// Sets the threads of oneDNN (and of every other OpenMP user in the process).
void set_matmul_threads(int threads);

}  // namespace copo::nn
