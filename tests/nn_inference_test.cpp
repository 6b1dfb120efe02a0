// Actor inference must not allocate in the step loop: Eigen's runtime malloc guard turns any
// heap allocation inside infer() into a failure.
// The guard is an eigen_assert: keep assertions on in this file even in Release builds.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <gtest/gtest.h>

#include "common/nn/mlp.h"

namespace copo::nn {
namespace {

TEST(MlpInference, NoAllocationAfterReserveAndSameResultAsForward) {
  Mlp<float> policy({92, 256, 256, 4});
  Rng rng(2);
  policy.init_normc(rng, 1.0, 0.01);
  Mlp<float>::Workspace infer_ws, ref_ws;
  policy.reserve(infer_ws, 48);
  // Actors infer on one thread (Eigen's multi-threaded GEMM allocates its thread table).
  const int threads = Eigen::nbThreads();
  Eigen::setNbThreads(1);
  const Mlp<float>::Matrix x = Mlp<float>::Matrix::Random(92, 48);
  for (int n : {48, 40, 13, 1}) {
    Eigen::internal::set_is_malloc_allowed(false);
    const auto y = policy.infer(x.leftCols(n), infer_ws);
    const float first = y(0, 0);
    Eigen::internal::set_is_malloc_allowed(true);
    const Mlp<float>::Matrix ref = policy.forward(x.leftCols(n), ref_ws);
    EXPECT_EQ(y.cols(), n);
    EXPECT_FLOAT_EQ(first, ref(0, 0));
    EXPECT_LT((policy.infer(x.leftCols(n), infer_ws) - ref).cwiseAbs().maxCoeff(), 1e-5f);
  }
  Eigen::setNbThreads(threads);
}

// The guard itself works: an allocation while it is on aborts.
TEST(MlpInferenceDeathTest, TheGuardCatchesAllocations) {
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Mlp<float>::Matrix m(64, 64);
        m.setZero();
      },
      "heap allocation is forbidden");
}

}  // namespace
}  // namespace copo::nn
