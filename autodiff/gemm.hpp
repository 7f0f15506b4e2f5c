// Float products on libxsmm's JIT kernels where they beat Eigen's (bench/bench_gemm measures
// every product of an update in every GEMM library Debian has: libxsmm runs 256^3 at ~225
// GFLOP/s, about the core's FMA peak, against Eigen's ~145). libxsmm generates each kernel for
// the CPU it runs on, so a build without -march=native gets them too. A kernel is chosen once per
// shape and cached by libxsmm; a call allocates nothing.
#pragma once

#include "autodiff/tensor.hpp"

namespace mdpo::ad {

// Whether products may use libxsmm (on by default when it was found at build time). Off: every
// product is Eigen's; the tests compare the two.
void set_fast_gemm(bool on);
bool fast_gemm();

namespace detail {

// C (m x n, column-major, leading dimension ldc) = or += op(A) op(B), op(A) m x k. ta: A is stored
// column-major k x m (op(A) = Aᵀ), else m x k; tb likewise for B. Returns false, having done
// nothing, where Eigen is the faster choice or no kernel exists: the caller then uses Eigen.
bool fast_gemm(float* c, Index ldc, const float* a, Index lda, bool ta, const float* b, Index ldb,
               bool tb, Index m, Index k, Index n, bool add);

}  // namespace detail
}  // namespace mdpo::ad
