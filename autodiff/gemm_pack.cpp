#include "autodiff/gemm_pack.hpp"

#include <algorithm>

#include <immintrin.h>

#ifdef MDPO_HAVE_LIBXSMM
#include <libxsmm.h>
#endif

namespace mdpo::ad::detail {

namespace {

// ---- The plain loops, for a CPU without AVX-512 (BF16): the same bits, one at a time (the
// transpose's only without libxsmm, whose own one is faster). ----

#ifndef MDPO_HAVE_LIBXSMM
void transpose_loop(float* out, Index ldo, const float* in, Index ldi, Index rows, Index cols) {
  for (Index j = 0; j < cols; ++j) {
    for (Index i = 0; i < rows; ++i) out[i * ldo + j] = in[j * ldi + i];
  }
}
#endif

// Element (r, c) of op(X), X stored column-major (leading dimension ld) and transposed if t.
inline float at(const float* x, Index ld, bool t, Index r, Index c) {
  return t ? x[r * ld + c] : x[c * ld + r];
}
inline std::uint32_t word(float lo, float hi) {
  return static_cast<std::uint32_t>(bf16_bits(lo)) | static_cast<std::uint32_t>(bf16_bits(hi))
                                                         << 16;
}

void vnni_loop(std::uint32_t* out, const float* a, Index lda, bool ta, Index m, Index k) {
  for (Index p = 0; p < (k + 1) / 2; ++p) {
    for (Index i = 0; i < m; ++i) {
      const float hi = 2 * p + 1 < k ? at(a, lda, ta, i, 2 * p + 1) : 0.f;
      out[p * m + i] = word(at(a, lda, ta, i, 2 * p), hi);
    }
  }
}

void columns_loop(std::uint16_t* out, const float* b, Index ldb, bool tb, Index k, Index n) {
  const Index k2 = k + (k & 1);
  for (Index j = 0; j < n; ++j) {
    for (Index kk = 0; kk < k; ++kk) out[j * k2 + kk] = bf16_bits(at(b, ldb, tb, kk, j));
    if (k & 1) out[j * k2 + k] = 0;
  }
}

// ---- AVX-512 tiles ----

#define MDPO_AVX512 __attribute__((target("avx512f")))
#define MDPO_BF16 __attribute__((target("avx512f,avx512bw,avx512bf16")))

bool has_avx512() {
  static const bool yes = __builtin_cpu_supports("avx512f");
  return yes;
}
bool has_bf16() {
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                          __builtin_cpu_supports("avx512bf16");
  return yes;
}

// A mask of the first count of 16 lanes.
MDPO_AVX512 inline __mmask16 first(Index count) {
  if (count <= 0) return 0;
  return static_cast<__mmask16>(count >= 16 ? 0xffff : (1u << count) - 1);
}

// r[c] holds row c of a 16 x 16 tile of 32-bit values; afterwards r[c] holds its column c.
MDPO_AVX512 inline void transpose16(__m512i r[16]) {
  __m512i t[16];
  for (int i = 0; i < 16; i += 2) {  // 2 x 2 blocks
    t[i] = _mm512_unpacklo_epi32(r[i], r[i + 1]);
    t[i + 1] = _mm512_unpackhi_epi32(r[i], r[i + 1]);
  }
  for (int i = 0; i < 16; i += 4) {  // 4 x 4 blocks, within each 128-bit lane
    r[i] = _mm512_unpacklo_epi64(t[i], t[i + 2]);
    r[i + 1] = _mm512_unpackhi_epi64(t[i], t[i + 2]);
    r[i + 2] = _mm512_unpacklo_epi64(t[i + 1], t[i + 3]);
    r[i + 3] = _mm512_unpackhi_epi64(t[i + 1], t[i + 3]);
  }
  for (int i = 0; i < 4; ++i) {  // the 4 x 4 grid of lanes
    t[i] = _mm512_shuffle_i32x4(r[i], r[i + 4], 0x88);
    t[i + 4] = _mm512_shuffle_i32x4(r[i], r[i + 4], 0xdd);
    t[i + 8] = _mm512_shuffle_i32x4(r[i + 8], r[i + 12], 0x88);
    t[i + 12] = _mm512_shuffle_i32x4(r[i + 8], r[i + 12], 0xdd);
  }
  for (int i = 0; i < 4; ++i) {
    r[i] = _mm512_shuffle_i32x4(t[i], t[i + 8], 0x88);
    r[i + 8] = _mm512_shuffle_i32x4(t[i], t[i + 8], 0xdd);
    r[i + 4] = _mm512_shuffle_i32x4(t[i + 4], t[i + 12], 0x88);
    r[i + 12] = _mm512_shuffle_i32x4(t[i + 4], t[i + 12], 0xdd);
  }
}

// transpose() in 16 x 16 tiles, the edges masked.
MDPO_AVX512 void transpose_tiles(float* out, Index ldo, const float* in, Index ldi, Index rows,
                                 Index cols) {
  for (Index j = 0; j < cols; j += 16) {
    const Index nj = std::min<Index>(16, cols - j);
    for (Index i = 0; i < rows; i += 16) {
      const Index ni = std::min<Index>(16, rows - i);
      __m512i r[16];
      for (int c = 0; c < 16; ++c) {
        r[c] = c < nj ? _mm512_maskz_loadu_epi32(first(ni), in + (j + c) * ldi + i)
                      : _mm512_setzero_si512();
      }
      transpose16(r);
      for (Index c = 0; c < ni; ++c)
        _mm512_mask_storeu_epi32(out + (i + c) * ldo + j, first(nj), r[c]);
    }
  }
}

// 16 words from 32 consecutive floats x[0..count): the pairs (x[2w], x[2w+1]), zero past count.
MDPO_BF16 inline __m512i pairs_along(const float* x, Index count) {
  const __m512 lo = _mm512_maskz_loadu_ps(first(count), x);
  const __m512 hi = _mm512_maskz_loadu_ps(first(count - 16), x + 16);
  return (__m512i)_mm512_cvtne2ps_pbh(hi, lo);
}

// 16 words (x[w], y[w]) from count floats of x and of y (zeros past count; all of y zero if
// y is null: the pad of an odd k).
MDPO_BF16 inline __m512i pairs_across(const float* x, const float* y, Index count) {
  // cvtne2ps(y, x) holds x in its low 16 lanes and y in its high 16; interleaving them gives
  // the pairs.
  const __m512i interleave =
      _mm512_set_epi16(31, 15, 30, 14, 29, 13, 28, 12, 27, 11, 26, 10, 25, 9, 24, 8, 23, 7, 22, 6,
                       21, 5, 20, 4, 19, 3, 18, 2, 17, 1, 16, 0);
  const __mmask16 m = first(count);
  const __m512 xv = count >= 16 ? _mm512_loadu_ps(x) : _mm512_maskz_loadu_ps(m, x);
  const __m512 yv = !y            ? _mm512_setzero_ps()
                    : count >= 16 ? _mm512_loadu_ps(y)
                                  : _mm512_maskz_loadu_ps(m, y);
  return _mm512_permutexvar_epi16(interleave, (__m512i)_mm512_cvtne2ps_pbh(yv, xv));
}

// The transposed layouts, in 16 x 16 tiles: for each tile, load(a, b0, nb) gives the 16 words
// (a, b0..b0+nb) of row a (zero past nb); transposed, word (a, b) goes to out[b ldo + a].
template <class Load>
MDPO_BF16 void word_tiles(std::uint32_t* out, Index ldo, Index na, Index nb, const Load& load) {
  for (Index a0 = 0; a0 < na; a0 += 16) {
    const Index ca = std::min<Index>(16, na - a0);
    for (Index b0 = 0; b0 < nb; b0 += 16) {
      const Index cb = std::min<Index>(16, nb - b0);
      __m512i w[16];
      for (Index a = 0; a < 16; ++a) w[a] = a < ca ? load(a0 + a, b0, cb) : _mm512_setzero_si512();
      transpose16(w);
      for (Index b = 0; b < cb; ++b)
        _mm512_mask_storeu_epi32(out + (b0 + b) * ldo + a0, first(ca), w[b]);
    }
  }
}

// Words from pairs of consecutive columns (2p, 2p+1) of x (rows x k floats, a column k absent
// for an odd k): word (p, r) to out[p ldp + r], column pair by column pair; transposed, to
// out[r ldp + p] instead, in tiles of 16 x 16 words.
MDPO_BF16 void words_across(std::uint32_t* out, Index ldp, bool transposed, const float* x,
                            Index ldx, Index rows, Index k) {
  const Index np = (k + 1) / 2;
  if (!transposed) {  // streamed: tiles would read 32 columns at once for nothing
    for (Index p = 0; p < np; ++p) {
      const float* y = 2 * p + 1 < k ? x + (2 * p + 1) * ldx : nullptr;
      const float* xp = x + 2 * p * ldx;
      Index r = 0;
      for (; y && r + 16 <= rows; r += 16) {  // whole vectors: no masks on the way
        _mm512_storeu_si512(out + p * ldp + r, pairs_across(xp + r, y + r, 16));
      }
      for (; r < rows; r += 16) {
        _mm512_mask_storeu_epi32(out + p * ldp + r, first(rows - r),
                                 pairs_across(xp + r, y ? y + r : nullptr, rows - r));
      }
    }
    return;
  }
  word_tiles(out, ldp, np, rows, [x, ldx, k](Index p, Index r0, Index cr) MDPO_BF16 {
    const float* y = 2 * p + 1 < k ? x + (2 * p + 1) * ldx + r0 : nullptr;
    return pairs_across(x + 2 * p * ldx + r0, y, cr);
  });
}

// Words from the columns of x (k floats each, pairs of consecutive ones): word (c, p) to
// out[c ldp + p], column by column; transposed, to out[p ldp + c] instead, in tiles.
MDPO_BF16 void words_along(std::uint32_t* out, Index ldp, bool transposed, const float* x,
                           Index ldx, Index cols, Index k) {
  const Index np = (k + 1) / 2;
  if (!transposed) {
    for (Index c = 0; c < cols; ++c) {
      const float* xc = x + c * ldx;
      Index p = 0;
      for (; 2 * p + 32 <= k; p += 16) {  // whole vectors
        const __m512 lo = _mm512_loadu_ps(xc + 2 * p), hi = _mm512_loadu_ps(xc + 2 * p + 16);
        _mm512_storeu_si512(out + c * ldp + p, (__m512i)_mm512_cvtne2ps_pbh(hi, lo));
      }
      if (p < np) {
        _mm512_mask_storeu_epi32(out + c * ldp + p, first(np - p),
                                 pairs_along(xc + 2 * p, k - 2 * p));
      }
    }
    return;
  }
  word_tiles(out, ldp, cols, np, [x, ldx, k](Index c, Index p0, Index) MDPO_BF16 {
    return pairs_along(x + c * ldx + 2 * p0, k - 2 * p0);
  });
}

}  // namespace

void transpose(float* out, Index ldo, const float* in, Index ldi, Index rows, Index cols) {
  if (has_avx512()) return transpose_tiles(out, ldo, in, ldi, rows, cols);
#ifdef MDPO_HAVE_LIBXSMM
  // Without AVX-512, libxsmm's own transpose, as before the tiles (faster than the plain loop).
  libxsmm_otrans(out, in, sizeof(float), rows, cols, ldi, ldo);
#else
  transpose_loop(out, ldo, in, ldi, rows, cols);
#endif
}

void bf16_vnni(std::uint32_t* out, const float* a, Index lda, bool ta, Index m, Index k) {
  if (!has_bf16()) return vnni_loop(out, a, lda, ta, m, k);
  // Plain A: the pair's two values are in columns 2p and 2p+1. Transposed A: A's row i is
  // stored contiguously, so its pairs are consecutive floats, and the tile is transposed.
  if (ta) return words_along(out, m, true, a, lda, m, k);
  words_across(out, m, false, a, lda, m, k);
}

void bf16_columns(std::uint16_t* out, const float* b, Index ldb, bool tb, Index k, Index n) {
  if (!has_bf16()) return columns_loop(out, b, ldb, tb, k, n);
  auto* words = reinterpret_cast<std::uint32_t*>(out);
  const Index ldp = (k + 1) / 2;  // words per column of out
  // Plain B: each column's pairs are consecutive floats. Transposed B: the pair's two values
  // are in stored columns kk and kk+1, and the tile is transposed.
  if (tb) return words_across(words, ldp, true, b, ldb, n, k);
  words_along(words, ldp, false, b, ldb, n, k);
}

}  // namespace mdpo::ad::detail
