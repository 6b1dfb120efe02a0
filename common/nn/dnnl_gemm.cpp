#include "common/nn/dnnl_gemm.h"

#include <omp.h>

#include <atomic>
#include <map>
#include <memory>
#include <oneapi/dnnl/dnnl.hpp>
#include <stdexcept>
#include <tuple>

namespace copo::nn {
namespace {

using dnnl::memory;

// The memory descriptions of one product, and its primitive.
struct Entry {
  memory::desc a, b, c, bias;
  std::shared_ptr<dnnl::matmul::primitive_desc> pd;
  std::shared_ptr<dnnl::matmul> prim;
};

struct Runtime {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
};

// The primitives, one cache per thread: one matmul primitive executed by two threads at once
// gave results that changed from run to run (measured: the learner's two update threads, whose
// products have the same shapes), and a primitive's work split (so its order of float sums) is
// fixed for the OpenMP thread count it was created with, which the key therefore includes.
using PrimitiveCache = std::map<std::pair<GemmDesc, int>, std::shared_ptr<const Entry>>;
PrimitiveCache& thread_cache() {
  thread_local PrimitiveCache cache;
  return cache;
}

std::atomic<uint64_t> flops{0};

Runtime& runtime() {
  static Runtime r;
  return r;
}

// One stream per thread: a stream is not meant to be shared between threads.
dnnl::stream& thread_stream() {
  thread_local dnnl::stream s(runtime().engine);
  return s;
}

memory::desc md(const GemmDesc& d, int rows, int cols, const std::array<int64_t, 3>& strides,
                memory::data_type type) {
  if (d.batch == 1) return memory::desc({rows, cols}, type, {strides[1], strides[2]});
  return memory::desc({d.batch, rows, cols}, type, {strides[0], strides[1], strides[2]});
}

// Shared: a caller keeps its entry even when the cache is cleared meanwhile.
std::shared_ptr<const Entry> entry(const GemmDesc& d) {
  Runtime& r = runtime();
  PrimitiveCache& entries = thread_cache();
  const std::pair<GemmDesc, int> key{d, omp_get_max_threads()};
  auto it = entries.find(key);
  if (it != entries.end()) return it->second;
  if (d.m <= 0 || d.k <= 0 || d.n <= 0 || d.batch <= 0)
    throw std::invalid_argument("gemm: empty or negative dimensions");
  // Batch remainders differ from one iteration to the next: keep the cache bounded.
  if (entries.size() >= 1024) entries.clear();
  auto e = std::make_shared<Entry>();
  const auto in_type = d.bf16 ? memory::data_type::bf16 : memory::data_type::f32;
  e->a = md(d, d.m, d.k, d.a_strides, in_type);
  e->b = md(d, d.k, d.n, d.b_strides, in_type);
  e->c = md(d, d.m, d.n, d.c_strides, memory::data_type::f32);
  if (d.bias)
    e->bias = d.batch == 1 ? memory::desc({1, d.n}, memory::data_type::f32, {d.n, 1})
                           : memory::desc({d.batch, 1, d.n}, memory::data_type::f32, {d.n, d.n, 1});
  dnnl::post_ops ops;
  if (d.accumulate) ops.append_sum(1.0f);
  if (d.tanh) ops.append_eltwise(1.0f, dnnl::algorithm::eltwise_tanh, 0.0f, 0.0f);
  dnnl::primitive_attr attr;
  attr.set_post_ops(ops);
  e->pd = std::make_shared<dnnl::matmul::primitive_desc>(
      dnnl::matmul::desc(e->a, e->b, e->bias, e->c), attr, r.engine);
  e->prim = std::make_shared<dnnl::matmul>(*e->pd);
  entries.emplace(key, e);
  return e;
}

}  // namespace

bool GemmDesc::operator<(const GemmDesc& o) const {
  return std::tie(batch, m, k, n, a_strides, b_strides, c_strides, bf16, bias, tanh, accumulate) <
         std::tie(o.batch, o.m, o.k, o.n, o.a_strides, o.b_strides, o.c_strides, o.bf16, o.bias,
                  o.tanh, o.accumulate);
}

const char* precision_name(Precision p) { return p == Precision::kBf16 ? "bf16" : "fp32"; }

CpuMatmulSupport cpu_matmul_support() {
  using dnnl::cpu_isa;
  static const std::pair<cpu_isa, const char*> kNames[] = {
      {cpu_isa::avx512_core_amx, "avx512_core_amx"},
      {cpu_isa::avx512_core_bf16, "avx512_core_bf16"},
      {cpu_isa::avx512_core_vnni, "avx512_core_vnni"},
      {cpu_isa::avx512_core, "avx512_core"},
      {cpu_isa::avx2_vnni, "avx2_vnni"},
      {cpu_isa::avx2, "avx2"},
      {cpu_isa::avx, "avx"},
      {cpu_isa::sse41, "sse41"}};
  const cpu_isa isa = dnnl::get_effective_cpu_isa();
  CpuMatmulSupport s;
  s.isa = "other";
  for (const auto& [k, name] : kNames)
    if (k == isa) s.isa = name;
  s.native_bf16 = isa == cpu_isa::avx512_core_amx || isa == cpu_isa::avx512_core_bf16;
  return s;
}

Precision resolve_precision(const std::string& name) {
  if (name == "fp32") return Precision::kFp32;
  if (name == "bf16") {
    // oneDNN runs bf16 natively on AMX / AVX512-BF16 and emulates it on other AVX-512 CPUs;
    // below AVX-512 it has no bf16 matmul.
    const CpuMatmulSupport cpu = cpu_matmul_support();
    if (cpu.isa.rfind("avx512", 0) != 0)
      throw std::invalid_argument("precision bf16 needs AVX-512 (oneDNN sees " + cpu.isa +
                                  "); use auto or fp32");
    return Precision::kBf16;
  }
  if (name == "auto") return cpu_matmul_support().native_bf16 ? Precision::kBf16 : Precision::kFp32;
  throw std::invalid_argument("precision must be auto, fp32 or bf16, got '" + name + "'");
}

GemmDesc gemm_desc(int m, int k, int n, int64_t lda, bool a_transposed, int64_t ldb,
                   bool b_transposed, int64_t ldc) {
  GemmDesc d;
  d.m = m;
  d.k = k;
  d.n = n;
  d.a_strides =
      a_transposed ? std::array<int64_t, 3>{0, 1, lda} : std::array<int64_t, 3>{0, lda, 1};
  d.b_strides =
      b_transposed ? std::array<int64_t, 3>{0, 1, ldb} : std::array<int64_t, 3>{0, ldb, 1};
  d.c_strides = {0, ldc, 1};
  return d;
}

void gemm(const GemmDesc& d, const void* a, const void* b, float* c, const float* bias) {
  const std::shared_ptr<const Entry> e = entry(d);
  const dnnl::engine& engine = runtime().engine;
  if (d.bias && !bias)
    throw std::invalid_argument("gemm: the description has a bias but none was given");
  // oneDNN takes non-const handles; it does not write to the inputs.
  std::unordered_map<int, memory> args{
      {DNNL_ARG_SRC, memory(e->a, engine, const_cast<void*>(a))},
      {DNNL_ARG_WEIGHTS, memory(e->b, engine, const_cast<void*>(b))},
      {DNNL_ARG_DST, memory(e->c, engine, c)}};
  if (d.bias) args.emplace(DNNL_ARG_BIAS, memory(e->bias, engine, const_cast<float*>(bias)));
  e->prim->execute(thread_stream(), args);
  thread_stream().wait();
  flops.fetch_add(2ull * uint64_t(d.batch) * uint64_t(d.m) * uint64_t(d.k) * uint64_t(d.n),
                  std::memory_order_relaxed);
}

std::string gemm_kernel(const GemmDesc& d) { return entry(d)->pd->impl_info_str(); }

uint64_t gemm_flops() { return flops.load(std::memory_order_relaxed); }

void set_matmul_threads(int threads) {
  if (threads > 0) omp_set_num_threads(threads);
}

}  // namespace copo::nn
