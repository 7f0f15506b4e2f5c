// Threads of the matrix products. mdpo starts single-threaded; set_threads(n) splits each large
// product C (+)= A B by C's columns into n blocks, one per OpenMP thread, each block a
// single-threaded product (libxsmm's or Eigen's, gemm.hpp). (Eigen's own parallel GEMM shares
// packed blocks between the threads and spins on them: measured here at 1.27x on 2 cores for 256^3,
// against 1.89x for the column split.) Results are the same for the same n, run after run; a block
// has the same arithmetic as the whole product, so they match the single-threaded ones too (a
// bf16 product runs whole: libxsmm's bf16 kernels do not keep that, threads.cpp).
#pragma once

#include <type_traits>

#include "autodiff/gemm.hpp"
#include "autodiff/tensor.hpp"

namespace mdpo::ad {

void set_threads(int n);
int threads();

namespace detail {
// Products below this many multiply-adds, or with fewer than 32 columns per thread, run whole.
inline constexpr double kMinParallelWork = 256.0 * 256.0 * 32.0;
int product_blocks(Index m, Index k, Index n);

// Whether an Eigen expression is a float matrix in memory, column-major or the transpose of one.
template <class X>
constexpr bool is_raw_float() {
  using T = std::decay_t<X>;
  return std::is_same_v<typename T::Scalar, float> &&
         (Eigen::internal::traits<T>::Flags & Eigen::DirectAccessBit) &&
         T::InnerStrideAtCompileTime == 1 && T::RowsAtCompileTime == Eigen::Dynamic &&
         T::ColsAtCompileTime == Eigen::Dynamic;
}

// Columns c0..c1 of dst (+)= lhs rhs: a libxsmm kernel where it is faster (gemm.hpp), else Eigen.
template <class Dst, class Lhs, class Rhs>
void product_columns(Dst& dst, const Lhs& lhs, const Rhs& rhs, bool add, Index c0, Index c1) {
  if constexpr (is_raw_float<Dst>() && is_raw_float<Lhs>() && is_raw_float<Rhs>() &&
                !std::decay_t<Dst>::IsRowMajor) {
    // A row-major view (a transpose) of column-major storage: op(X) = storedᵀ.
    constexpr bool ta = std::decay_t<Lhs>::IsRowMajor, tb = std::decay_t<Rhs>::IsRowMajor;
    const float* b = rhs.data() + (tb ? c0 : c0 * rhs.outerStride());
    if (fast_gemm(dst.data() + c0 * dst.outerStride(), dst.outerStride(), lhs.data(),
                  lhs.outerStride(), ta, b, rhs.outerStride(), tb, lhs.rows(), lhs.cols(), c1 - c0,
                  add)) {
      return;
    }
  }
  if (add) {
    dst.middleCols(c0, c1 - c0).noalias() += lhs * rhs.middleCols(c0, c1 - c0);
  } else {
    dst.middleCols(c0, c1 - c0).noalias() = lhs * rhs.middleCols(c0, c1 - c0);
  }
}

}  // namespace detail

// dst (+)= lhs rhs on the calling thread only (inside a parallel region, for one).
template <class Dst, class Lhs, class Rhs>
void product_here(Dst&& dst, const Lhs& lhs, const Rhs& rhs, bool add) {
  detail::product_columns(dst, lhs, rhs, add, 0, rhs.cols());
}

// dst = lhs rhs (add = false) or dst += lhs rhs (add = true); lhs and rhs may be transposes.
template <class Dst, class Lhs, class Rhs>
void product(Dst&& dst, const Lhs& lhs, const Rhs& rhs, bool add) {
  const int blocks = detail::product_blocks(lhs.rows(), lhs.cols(), rhs.cols());
  const Index n = rhs.cols();
  if (blocks == 1) {
    detail::product_columns(dst, lhs, rhs, add, 0, n);
    return;
  }
#pragma omp parallel for num_threads(blocks) schedule(static)
  for (int b = 0; b < blocks; ++b) {
    detail::product_columns(dst, lhs, rhs, add, n * b / blocks, n * (b + 1) / blocks);
  }
}

}  // namespace mdpo::ad
