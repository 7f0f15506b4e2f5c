// Float products on libxsmm's JIT kernels where they beat Eigen's (bench/bench_gemm measures
// every product of an update in every GEMM library Debian has: libxsmm runs 256^3 at ~225
// GFLOP/s, about the core's FMA peak, against Eigen's ~145). libxsmm generates each kernel for
// the CPU it runs on, so a build without -march=native gets them too. A kernel is chosen once per
// shape and cached by libxsmm; a call allocates nothing.
#pragma once

#include <string>

#include "autodiff/tensor.hpp"

namespace mdpo::ad {

// fp32: float products in float. bf16: float products with an inner size and a column count of
// 16 or more (all but the networks' output layers) take their inputs rounded to bfloat16 (8 bits
// of mantissa, round to nearest even) and accumulate and return float, as PyTorch's autocast
// does; everything else (weights, Adam, losses, elementwise ops, double tapes) stays as it is.
// bf16_backward: only the products of a backward sweep (the gradients') take bf16 inputs; the
// forward pass stays fp32, so the values (Q, log pi, the losses) are fp32's. Measured on a SAC
// Walker2d checkpoint (bench/bf16_error): bf16's error in the critic's gradient comes from the
// forward pass, 9-11% against 0.2% from the backward one.
enum class Precision { fp32, bf16, bf16_backward };

// Whether this CPU and build can run bf16 products at speed (libxsmm's kernels for AVX-512 BF16 or
// AMX, detected at run time); if not, why not, in one line.
bool bf16_supported(std::string* why = nullptr);
// Throws std::runtime_error (the one line of bf16_supported) where bf16 is not supported.
void set_precision(Precision p);
Precision precision();

// Whether products may use libxsmm (on by default when it was found at build time). Off: every
// product is Eigen's; the tests compare the two.
void set_fast_gemm(bool on);
bool fast_gemm();

namespace detail {

// Whether a product of inner size k and n columns takes bf16 inputs (precision() is bf16, or
// bf16_backward inside a backward sweep, and the product is large enough to gain from it).
bool runs_in_bf16(Index k, Index n);

// Marks a tape's backward sweep while it lives (Tape::sweep), for bf16_backward.
class BackwardSweep {
 public:
  BackwardSweep();
  ~BackwardSweep();
  BackwardSweep(const BackwardSweep&) = delete;
  BackwardSweep& operator=(const BackwardSweep&) = delete;
};

// C (m x n, column-major, leading dimension ldc) = or += op(A) op(B), op(A) m x k. ta: A is stored
// column-major k x m (op(A) = Aᵀ), else m x k; tb likewise for B. Returns false, having done
// nothing, where Eigen is the faster choice or no kernel exists: the caller then uses Eigen.
bool fast_gemm(float* c, Index ldc, const float* a, Index lda, bool ta, const float* b, Index ldb,
               bool tb, Index m, Index k, Index n, bool add);

}  // namespace detail
}  // namespace mdpo::ad
