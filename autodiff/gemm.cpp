#include "autodiff/gemm.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <immintrin.h>

#ifdef MDPO_HAVE_LIBXSMM
#include <libxsmm.h>
#endif

namespace mdpo::ad {

namespace {
#ifdef MDPO_HAVE_LIBXSMM
bool g_fast = true;
#else
bool g_fast = false;
#endif
}  // namespace

void set_fast_gemm(bool on) {
#ifdef MDPO_HAVE_LIBXSMM
  g_fast = on;
#else
  (void)on;
#endif
}

bool fast_gemm() { return g_fast; }

namespace {
Precision g_precision = Precision::fp32;
}

bool bf16_supported(std::string* why) {
  std::string reason;
#ifdef MDPO_HAVE_LIBXSMM
  const int arch = libxsmm_get_target_archid();
  if (arch < LIBXSMM_X86_AVX512_CPX) {
    reason = std::string("--precision bf16: this CPU has no AVX-512 BF16 or AMX (libxsmm sees ") +
             libxsmm_get_target_arch() + "); use --precision fp32";
  }
#else
  reason =
      "--precision bf16: this build has no libxsmm (scripts/install-deps installs "
      "libxsmm-dev; then rebuild)";
#endif
  if (why) *why = reason;
  return reason.empty();
}

void set_precision(Precision p) {
  std::string why;
  if (p == Precision::bf16 && !bf16_supported(&why)) throw std::runtime_error(why);
  g_precision = p;
}

Precision precision() { return g_precision; }

#ifdef MDPO_HAVE_LIBXSMM
namespace {

// libxsmm's kernels read A untransposed: a transposed operand is first copied into this
// thread's buffer, which grows to the largest operand once and is reused after.
float* transpose_scratch(int slot, Index size) {
  thread_local std::vector<float> buffers[2];
  std::vector<float>& v = buffers[slot];
  if (static_cast<Index>(v.size()) < size) v.resize(static_cast<std::size_t>(size));
  return v.data();
}

// A transposed operand made a dense plain one in this thread's scratch: A stored k x m (leading
// dimension lda) becomes m x k, B stored n x k becomes k x n, their leading dimensions m and k.
void untranspose(const float*& a, Index& lda, bool ta, const float*& b, Index& ldb, bool tb,
                 Index m, Index k, Index n) {
  if (ta) {
    float* t = transpose_scratch(0, m * k);
    libxsmm_otrans(t, a, sizeof(float), k, m, lda, m);
    a = t;
    lda = m;
  }
  if (tb) {
    float* t = transpose_scratch(1, k * n);
    libxsmm_otrans(t, b, sizeof(float), n, k, ldb, k);
    b = t;
    ldb = k;
  }
}

// Where Eigen wins (bench_gemm, 1 thread): a single output column (a matrix-vector product), and
// Aᵀ B with few output columns, where the copy of A costs more than the product saves.
bool eigen_is_faster(bool ta, Index n) { return n < 2 || (ta && n < 16); }

// bf16 pays where both k and n are at least 16 (bench_update's BM_SacGemmShape, 1 thread: 256^3
// 1.8x, 256x17x256 1.6x, Aᵀ B 1.5x; but 256x256x6 0.64x and Aᵀ B with 1 or 6 columns 3-16x
// slower, the operands' conversion costing more than the product saves). The others, the
// networks' output layers (2% of an update's multiply-adds), stay fp32.
bool bf16_pays(Index k, Index n) { return k >= 16 && n >= 16; }

// bf16 operands: float rounded to nearest even, the top 16 bits kept (NaN and infinity are never
// met: a non-finite value stops the run before it reaches a product).
inline std::uint32_t bf16_bits(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  return (u + 0x7fffu + ((u >> 16) & 1u)) >> 16;
}
inline std::uint32_t bf16_pair(float lo, float hi) { return bf16_bits(lo) | bf16_bits(hi) << 16; }

std::uint32_t* bf16_scratch(int slot, Index words) {
  thread_local std::vector<std::uint32_t> buffers[3];
  std::vector<std::uint32_t>& v = buffers[slot];
  if (static_cast<Index>(v.size()) < words) v.resize(static_cast<std::size_t>(words));
  return v.data();
}

// The conversions use AVX-512 BF16's own instruction (VCVTNE2PS2BF16: 32 floats to bfloat16,
// nearest even, in one step; 3x the speed of the integer rounding above, vectorized), which
// every CPU that runs bf16 products has (bf16_supported); the integer rounding does the tails.
// The instruction reads denormal inputs (below 1.2e-38) as zero, an error far below bf16's.
#define MDPO_BF16_TARGET __attribute__((target("avx512f,avx512bw,avx512bf16")))

// A (m x k, column-major) in libxsmm's VNNI layout: k in pairs, the pair (A(i, 2p), A(i, 2p+1))
// in one 32-bit word at p m + i; an odd k ends with a zero column.
MDPO_BF16_TARGET void a_to_vnni(std::uint32_t* out, const float* a, Index lda, Index m, Index k) {
  // cvtne2ps(y, x) holds x[0..15] in its low half and y[0..15] in its high half: interleaved
  // 16-bit lanes give the pairs (x[i], y[i]).
  const __m512i pairs = _mm512_set_epi16(31, 15, 30, 14, 29, 13, 28, 12, 27, 11, 26, 10, 25, 9, 24,
                                         8, 23, 7, 22, 6, 21, 5, 20, 4, 19, 3, 18, 2, 17, 1, 16, 0);
  for (Index p = 0; p < k / 2; ++p) {
    const float *x = a + 2 * p * lda, *y = x + lda;
    std::uint32_t* o = out + p * m;
    Index i = 0;
    for (; i + 16 <= m; i += 16) {
      const __m512bh h = _mm512_cvtne2ps_pbh(_mm512_loadu_ps(y + i), _mm512_loadu_ps(x + i));
      _mm512_storeu_si512(o + i, _mm512_permutexvar_epi16(pairs, (__m512i)h));
    }
    for (; i < m; ++i) o[i] = bf16_pair(x[i], y[i]);
  }
  if (k & 1) {
    const float* x = a + (k - 1) * lda;
    std::uint32_t* o = out + k / 2 * m;
    for (Index i = 0; i < m; ++i) o[i] = bf16_bits(x[i]);
  }
}

// B (k x n, column-major) as bf16 with leading dimension k rounded up to even (zero-padded).
MDPO_BF16_TARGET void b_to_bf16(std::uint16_t* out, const float* b, Index ldb, Index k, Index n) {
  const Index k2 = k + (k & 1);
  for (Index j = 0; j < n; ++j) {
    const float* x = b + j * ldb;
    std::uint16_t* o = out + j * k2;
    Index kk = 0;
    for (; kk + 32 <= k; kk += 32) {
      const __m512bh h = _mm512_cvtne2ps_pbh(_mm512_loadu_ps(x + kk + 16), _mm512_loadu_ps(x + kk));
      _mm512_storeu_si512(o + kk, (__m512i)h);
    }
    for (; kk < k; ++kk) o[kk] = static_cast<std::uint16_t>(bf16_bits(x[kk]));
    if (k & 1) o[k] = 0;
  }
}

bool bf16_gemm(float* c, Index ldc, const float* a, Index lda, bool ta, const float* b, Index ldb,
               bool tb, Index m, Index k, Index n, bool add) {
  const Index k2 = k + (k & 1);
  const libxsmm_blasint mm = m, nn = n, kk = k2, ld_a = m, ld_b = k2, ld_c = ldc;
  const float alpha = 1, beta = add ? 1.f : 0.f;
  const int flags = LIBXSMM_GEMM_FLAG_VNNI_A;
  const libxsmm_bsmmfunction kernel =
      libxsmm_bsmmdispatch(mm, nn, kk, &ld_a, &ld_b, &ld_c, &alpha, &beta, &flags, nullptr);
  if (!kernel) return false;
  // A transposed A is converted first, in memory order, and then transposed as bf16 words by
  // libxsmm: stored Aᵀ (k x m) holds each row of A contiguously, so its bf16 pairs along k are
  // already VNNI words, and transposing the words (k2/2 x m) gives A's VNNI layout with half the
  // bytes of transposing the floats (256³ Aᵀ: 109-124 µs against 129-157). A transposed B is
  // transposed as floats first: libxsmm's 16-bit transpose is slower than that (148-163 µs
  // against 124-142).
  std::uint32_t* av = bf16_scratch(0, m * k2 / 2);
  auto* bv = reinterpret_cast<std::uint16_t*>(bf16_scratch(1, (k2 * n + 1) / 2));
  if (ta) {
    std::uint32_t* t = bf16_scratch(2, m * k2 / 2);
    b_to_bf16(reinterpret_cast<std::uint16_t*>(t), a, lda, k, m);  // m columns of k2
    libxsmm_otrans(av, t, 4, k2 / 2, m, k2 / 2, m);
  } else {
    a_to_vnni(av, a, lda, m, k);
  }
  untranspose(a, lda, false, b, ldb, tb, m, k, n);
  b_to_bf16(bv, b, ldb, k, n);
  kernel(reinterpret_cast<const libxsmm_bfloat16*>(av),
         reinterpret_cast<const libxsmm_bfloat16*>(bv), c);
  return true;
}

}  // namespace

bool detail::fast_gemm(float* c, Index ldc, const float* a, Index lda, bool ta, const float* b,
                       Index ldb, bool tb, Index m, Index k, Index n, bool add) {
  if (m == 0 || n == 0 || k == 0) return false;
  if (g_precision == Precision::bf16 && bf16_pays(k, n)) {
    return bf16_gemm(c, ldc, a, lda, ta, b, ldb, tb, m, k, n, add);
  }
  if (!g_fast || eigen_is_faster(ta, n)) return false;
  // Leading dimensions as they are; a transposed operand is made a dense plain one first.
  const libxsmm_blasint mm = m, nn = n, kk = k, ld_a = ta ? m : lda, ld_b = tb ? k : ldb,
                        ld_c = ldc;
  const float alpha = 1, beta = add ? 1.f : 0.f;
  const libxsmm_smmfunction kernel =
      libxsmm_smmdispatch(mm, nn, kk, &ld_a, &ld_b, &ld_c, &alpha, &beta, nullptr, nullptr);
  if (!kernel) return false;
  untranspose(a, lda, ta, b, ldb, tb, m, k, n);
  kernel(a, b, c);
  return true;
}
#else
bool detail::fast_gemm(float*, Index, const float*, Index, bool, const float*, Index, bool, Index,
                       Index, Index, bool) {
  return false;
}
#endif

}  // namespace mdpo::ad
