// Operand packing for the products of gemm.cpp: a transposed float operand made a plain one, and
// float operands rounded to bfloat16 in the layouts libxsmm's bf16 kernels read. Each is one pass
// in 16 x 16 register tiles on AVX-512 (a transposed operand is converted and transposed in the
// same pass); elsewhere a plain loop does the same, bit for bit.
#pragma once

#include <cstdint>

#include "autodiff/tensor.hpp"

namespace mdpo::ad::detail {

// out (cols x rows, column-major, leading dimension ldo) = the transpose of in (rows x cols,
// column-major, leading dimension ldi). 256 x 256: 10 us against libxsmm_otrans' 30 (bench_gemm).
void transpose(float* out, Index ldo, const float* in, Index ldi, Index rows, Index cols);

// x rounded to bfloat16, nearest even (the top 16 bits kept). NaN and infinity are never met: a
// non-finite value stops the run before it reaches a product.
inline std::uint16_t bf16_bits(float x) {
  std::uint32_t u;
  __builtin_memcpy(&u, &x, sizeof u);
  return static_cast<std::uint16_t>((u + 0x7fffu + ((u >> 16) & 1u)) >> 16);
}

// The packing below needs AVX-512 BF16 (VCVTNE2PS2BF16); the caller checks bf16_supported().
// Its rounding is bf16_bits' except for denormal inputs (below 1.2e-38), which it reads as zero,
// an error far below bf16's.

// A (m x k) in libxsmm's VNNI layout: k in pairs, the pair (A(i, 2p), A(i, 2p+1)) in one 32-bit
// word (low half first) at p m + i; an odd k ends with a zero. A is stored column-major m x k
// (leading dimension lda), or, ta, k x m (A transposed).
void bf16_vnni(std::uint32_t* out, const float* a, Index lda, bool ta, Index m, Index k);

// B (k x n) as bf16, column-major with leading dimension k rounded up to even (a zero pads an odd
// k). B is stored column-major k x n (leading dimension ldb), or, tb, n x k.
void bf16_columns(std::uint16_t* out, const float* b, Index ldb, bool tb, Index k, Index n);

}  // namespace mdpo::ad::detail
