// The number of threads the learner's GEMMs use. Eigen picks its GEMM blocking from it, which
// changes the order of float sums: a run is bit-reproducible for the same seed, build, CPU kind
// and thread count, not across thread counts.
#pragma once

#include <Eigen/Core>

namespace copo::learner {

// requested <= 0 keeps OpenMP's default (OMP_NUM_THREADS, else the cores). Returns the count used.
inline int use_gemm_threads(int requested) {
  if (requested > 0) Eigen::setNbThreads(requested);
  return Eigen::nbThreads();
}

}  // namespace copo::learner
