// The number of threads the learner's matrix products use (Eigen's GEMMs and oneDNN's, both on
// OpenMP). Both pick their blocking from it, which changes the order of float sums: a run is
// bit-reproducible for the same seed, build, CPU kind and thread count, not across thread counts.
#pragma once

#include <Eigen/Core>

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

}  // namespace copo::learner
