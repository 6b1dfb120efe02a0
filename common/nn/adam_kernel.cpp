// Adam's element-wise step (common/nn/vector_kernels.h), in its own file so that a process that
// only runs inference (copo_actor) links no optimiser code.
#include <cmath>

#include "common/nn/kernel_clones.h"
#include "common/nn/vector_kernels.h"

namespace copo::nn {

COPO_CLONES void adam_update(float* __restrict params, const float* __restrict grads,
                             double* __restrict m, double* __restrict v, size_t n, double lr,
                             double beta1, double beta2, double c1, double c2, double eps) {
  for (size_t i = 0; i < n; ++i) {
    const double g = grads[i];
    m[i] = beta1 * m[i] + (1.0 - beta1) * g;
    v[i] = beta2 * v[i] + (1.0 - beta2) * g * g;
    params[i] -= static_cast<float>(lr * (m[i] / c1) / (std::sqrt(v[i] / c2) + eps));
  }
}

}  // namespace copo::nn
