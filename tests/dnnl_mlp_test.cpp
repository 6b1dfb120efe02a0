// The oneDNN path (DnnlMlp, FusedValueNets) against the Eigen reference Mlp: outputs and
// gradients in fp32 to float rounding, in bf16 to bf16 rounding; the kernels around the
// products against plain loops.
#include "common/nn/dnnl_mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "common/nn/mlp.h"
#include "common/nn/vector_kernels.h"

namespace copo::nn {
namespace {

using MlpF = Mlp<float>;

MlpF random_net(std::vector<int> sizes, uint64_t seed) {
  MlpF net(std::move(sizes));
  Rng rng(seed);
  net.init_normc(rng, 1.0, 0.5);
  for (float& p : net.params()) p += static_cast<float>(0.05 * rng.normal());  // non-zero biases
  return net;
}

MlpF::Matrix random_matrix(int rows, int cols, uint64_t seed) {
  Rng rng(seed);
  MlpF::Matrix m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = static_cast<float>(rng.normal());
  return m;
}

// Largest |a - b| relative to the largest |b|.
double rel_error(const float* a, const float* b, size_t n) {
  double err = 0, scale = 1e-30;
  for (size_t i = 0; i < n; ++i) {
    err = std::max(err, std::abs(double(a[i]) - b[i]));
    scale = std::max(scale, std::abs(double(b[i])));
  }
  return err / scale;
}

struct Reference {
  MlpF::Matrix out;
  std::vector<float> grads;
};

Reference reference(MlpF net, const MlpF::Matrix& x, const MlpF::Matrix& dy) {
  MlpF::Workspace ws;
  Reference r;
  r.out = net.forward(x, ws);
  net.zero_grad();
  net.backward(dy, ws);
  r.grads.assign(net.grads().begin(), net.grads().end());
  return r;
}

class DnnlMlpPrecision : public ::testing::TestWithParam<Precision> {};

TEST_P(DnnlMlpPrecision, MatchesTheEigenMlp) {
  const Precision p = GetParam();
  // fp32: summation order only. bf16: inputs and weights rounded to 8 bits of mantissa.
  const double tol = p == Precision::kFp32 ? 1e-5 : 3e-2;
  for (int batch : {1, 7, 512, 1000}) {
    const MlpF net = random_net({37, 64, 48, 4}, 3);
    const MlpF::Matrix x = random_matrix(37, batch, 4), dy = random_matrix(4, batch, 5);
    const Reference ref = reference(net, x, dy);
    DnnlMlp fast(net, p);
    const float* out = fast.forward(x.data(), batch);
    EXPECT_LT(rel_error(out, ref.out.data(), ref.out.size()), tol) << "batch " << batch;
    std::vector<float> grads(net.num_params(), 123.0f);
    fast.backward(dy.data(), grads);
    EXPECT_LT(rel_error(grads.data(), ref.grads.data(), grads.size()), tol) << "batch " << batch;
    // accumulate: a second backward adds the same gradient again.
    fast.backward(dy.data(), grads, true);
    for (size_t i = 0; i < grads.size(); ++i) grads[i] *= 0.5f;
    EXPECT_LT(rel_error(grads.data(), ref.grads.data(), grads.size()), tol) << "batch " << batch;
  }
}

TEST_P(DnnlMlpPrecision, LoadTakesChangedParameters) {
  MlpF net = random_net({10, 16, 2}, 7);
  const MlpF::Matrix x = random_matrix(10, 9, 8);
  DnnlMlp fast(net, GetParam());
  for (float& v : net.params()) v *= -1.5f;
  fast.load(net);
  MlpF::Workspace ws;
  const MlpF::Matrix want = net.forward(x, ws);
  EXPECT_LT(rel_error(fast.forward(x.data(), 9), want.data(), want.size()),
            GetParam() == Precision::kFp32 ? 1e-5 : 3e-2);
}

TEST_P(DnnlMlpPrecision, FusedValueNetsEqualSeparateNets) {
  const Precision p = GetParam();
  const double tol = p == Precision::kFp32 ? 1e-5 : 3e-2;
  std::vector<MlpF> nets;
  for (int s = 0; s < 3; ++s) nets.push_back(random_net({29, 32, 32, 1}, 10 + s));
  std::vector<const MlpF*> ptrs{&nets[0], &nets[1], &nets[2]};
  FusedValueNets fused(ptrs, p);
  for (int count : {3, 1}) {
    for (int batch : {5, 512}) {
      const MlpF::Matrix x = random_matrix(29, batch, 20), dv = random_matrix(count, batch, 21);
      const float* v = fused.forward(x.data(), batch, count);
      std::vector<std::vector<float>> grads(count);
      std::vector<std::span<float>> spans;
      for (int s = 0; s < count; ++s) {
        grads[s].assign(nets[s].num_params(), 0.0f);
        spans.emplace_back(grads[s]);
      }
      // dv as count rows of B values, as forward() lays the values out.
      std::vector<float> dv_rows(size_t(count) * batch);
      for (int s = 0; s < count; ++s)
        for (int j = 0; j < batch; ++j) dv_rows[size_t(s) * batch + j] = dv(s, j);
      fused.backward(dv_rows.data(), spans);
      for (int s = 0; s < count; ++s) {
        const Reference ref = reference(nets[s], x, dv.row(s));
        EXPECT_LT(rel_error(v + size_t(s) * batch, ref.out.data(), batch), tol)
            << "net " << s << " count " << count << " batch " << batch;
        EXPECT_LT(rel_error(grads[s].data(), ref.grads.data(), grads[s].size()), tol)
            << "net " << s << " count " << count << " batch " << batch;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Precisions, DnnlMlpPrecision,
                         ::testing::Values(Precision::kFp32, Precision::kBf16),
                         [](const auto& info) { return std::string(precision_name(info.param)); });

TEST(DnnlMlp, RefusesMisuse) {
  const MlpF net = random_net({3, 4, 1}, 1);
  DnnlMlp fast(net, Precision::kFp32);
  std::vector<float> g(net.num_params());
  EXPECT_THROW(fast.backward(g.data(), g), std::logic_error);
  EXPECT_THROW(fast.forward(g.data(), 0), std::invalid_argument);
  EXPECT_THROW(FusedValueNets({&net}, Precision::kFp32), std::invalid_argument);  // not {in,H,H,1}
  EXPECT_THROW(resolve_precision("fp16"), std::invalid_argument);
  EXPECT_EQ(resolve_precision("fp32"), Precision::kFp32);
  EXPECT_EQ(resolve_precision("auto"),
            cpu_matmul_support().native_bf16 ? Precision::kBf16 : Precision::kFp32);
}

uint16_t bf16_reference(float f) {
  // Round to nearest even by the definition: the two neighbours and the distance to each.
  uint32_t u;
  std::memcpy(&u, &f, 4);
  const uint32_t lo = u & 0xffff0000u, hi = lo + 0x10000u;
  float flo, fhi;
  std::memcpy(&flo, &lo, 4);
  std::memcpy(&fhi, &hi, 4);
  const double dlo = std::abs(double(f) - flo), dhi = std::abs(double(fhi) - f);
  if (dlo < dhi) return static_cast<uint16_t>(lo >> 16);
  if (dhi < dlo) return static_cast<uint16_t>(hi >> 16);
  return static_cast<uint16_t>(((lo >> 16) & 1u) ? hi >> 16 : lo >> 16);
}

TEST(VectorKernels, Bf16RoundsToNearestEven) {
  Rng rng(2);
  std::vector<float> x;
  for (int i = 0; i < 4000; ++i)
    x.push_back(static_cast<float>(rng.normal() * std::exp(4 * rng.normal())));
  // Exact ties: 1 + 2^-8 (rounds down to 1) and 1 + 3 * 2^-8 (rounds up).
  x.push_back(1.0f + 1.0f / 256);
  x.push_back(1.0f + 3.0f / 256);
  std::vector<uint16_t> y(x.size());
  to_bf16(x.data(), y.data(), x.size());
  for (size_t i = 0; i < x.size(); ++i) ASSERT_EQ(y[i], bf16_reference(x[i])) << x[i];
  EXPECT_EQ(y[x.size() - 2], 0x3f80);
  EXPECT_EQ(y[x.size() - 1], 0x3f82);
  const float nan = std::nanf("");
  uint16_t n;
  to_bf16(&nan, &n, 1);
  EXPECT_EQ(n & 0x7f80, 0x7f80);
  EXPECT_NE(n & 0x7f, 0);
}

TEST(VectorKernels, AdamUpdateIsTheAdamFormula) {
  std::vector<float> p{1.0f, -2.0f, 0.5f}, g{0.1f, -0.3f, 0.0f};
  std::vector<double> m{0.01, 0.0, -0.2}, v{0.001, 0.0, 0.04};
  std::vector<float> want = p;
  std::vector<double> wm = m, wv = v;
  const double lr = 3e-4, b1 = 0.9, b2 = 0.999, c1 = 1 - std::pow(b1, 3), c2 = 1 - std::pow(b2, 3);
  for (size_t i = 0; i < p.size(); ++i) {
    wm[i] = b1 * wm[i] + (1 - b1) * g[i];
    wv[i] = b2 * wv[i] + (1 - b2) * g[i] * g[i];
    want[i] -= static_cast<float>(lr * (wm[i] / c1) / (std::sqrt(wv[i] / c2) + 1e-8));
  }
  adam_update(p.data(), g.data(), m.data(), v.data(), p.size(), lr, b1, b2, c1, c2, 1e-8);
  EXPECT_EQ(p, want);
  EXPECT_EQ(m, wm);
  EXPECT_EQ(v, wv);
}

}  // namespace
}  // namespace copo::nn
