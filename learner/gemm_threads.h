// The number of threads the learner's matrix products use (Eigen's GEMMs and oneDNN's, both on
// OpenMP). Both pick their blocking from it, which changes the order of float sums: a run is
// bit-reproducible for the same seed, build, CPU kind and thread count, not across thread counts.
#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "common/nn/dnnl_gemm.h"

namespace copo::learner {

// requested <= 0 keeps OpenMP's default (OMP_NUM_THREADS, else the cores). Returns the count used.
inline int use_gemm_threads(int requested) {
  if (requested > 0) {
    Eigen::setNbThreads(requested);
    nn::set_matmul_threads(requested);
  }
  return Eigen::nbThreads();
}

// The learner's threads (`requested`; <= 0: OpenMP's default) shared by the update's tasks
// (TrainConfig::update_threads): each task's products get requested / update_threads, at least
// one. Returns the threads per product.
inline int use_learner_threads(int requested, int update_threads) {
  const int total = requested > 0 ? requested : Eigen::nbThreads();
  return use_gemm_threads(std::max(1, total / std::max(1, update_threads)));
}

}  // namespace copo::learner
