#include "autodiff/gemm.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "autodiff/gemm_pack.hpp"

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
// Not thread-local: a backward's products may run on the pool's threads (linear_pair).
bool g_in_backward = false;
}  // namespace

detail::BackwardSweep::BackwardSweep() { g_in_backward = true; }
detail::BackwardSweep::~BackwardSweep() { g_in_backward = false; }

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
  if (p != Precision::fp32 && !bf16_supported(&why)) throw std::runtime_error(why);
  g_precision = p;
}

Precision precision() { return g_precision; }

#ifdef MDPO_HAVE_LIBXSMM
namespace {

// libxsmm 1.17's float kernels read a transposed B themselves (LIBXSMM_GEMM_FLAG_TRANS_B, at
// the plain kernel's speed), but not a transposed A: that one is first copied into this
// thread's buffer, which grows to the largest operand once and is reused after. A stored k x m
// (leading dimension lda) becomes m x k, leading dimension m.
const float* untranspose_a(const float* a, Index lda, Index m, Index k) {
  thread_local std::vector<float> buffer;
  if (static_cast<Index>(buffer.size()) < m * k) buffer.resize(static_cast<std::size_t>(m * k));
  detail::transpose(buffer.data(), m, a, lda, k, m);
  return buffer.data();
}

// Where Eigen wins (bench_gemm, 1 thread): a single output column (a matrix-vector product), and
// Aᵀ B with few output columns, where the copy of A costs as much as the product saves (with
// the tiled transpose, 256x256x6 Aᵀ took 13.2 µs on libxsmm against Eigen's 12.9).
bool eigen_is_faster(bool ta, Index n) { return n < 2 || (ta && n < 16); }

// bf16 pays where both k and n are at least 16 (bench_update's BM_SacGemmShape, 1 thread: 256^3
// 1.8x, 256x17x256 1.6x, Aᵀ B 1.5x; but 256x256x6 0.64x and Aᵀ B with 1 or 6 columns 3-16x
// slower, the operands' conversion costing more than the product saves). The others, the
// networks' output layers (2% of an update's multiply-adds), stay fp32.
bool bf16_pays(Index k, Index n) { return k >= 16 && n >= 16; }

// Products of more than kTile rows or inner size go in tiles of A, each row slice of C summed
// over its inner slices in order: libxsmm's kernels do no cache blocking (they stream all of A
// once per panel of C's columns), and a tile of A stays in L2. Standalone, libxsmm 1.17: 256 x
// 1024 x 1024 at 180 against 143 GFLOP/s, 1024 x 256 x 1024 at 195 against 142-153. The sums
// are the same bit for bit: an inner slice's kernel starts from the float C the previous one
// stored, and the last row slice takes the rows left over (kTile to 2 kTile - 1 rows), since a
// kernel for a short slice of its own (1-16 rows) accumulates those rows differently (measured).
constexpr Index kTile = 256;

// f(rows, depth, beta, i, p) for tile (i, p), rows i.. and inner slice p.., in order; beta is 1
// onto C (add) or onto the previous slice's sum, else 0. Stops at the first f that is false.
template <class F>
bool for_tiles(Index m, Index k, bool add, const F& f) {
  const Index row_slices = std::max<Index>(1, m / kTile);
  for (Index t = 0; t < row_slices; ++t) {
    const Index i = t * kTile, rows = t + 1 < row_slices ? kTile : m - i;
    for (Index p = 0; p < k; p += kTile) {
      if (!f(rows, std::min(kTile, k - p), add || p > 0 ? 1.f : 0.f, i, p)) return false;
    }
  }
  return true;
}

// A thread's buffers for the bf16 operands, grown to the largest once.
std::uint32_t* bf16_scratch(int slot, Index words) {
  thread_local std::vector<std::uint32_t> buffers[2];
  std::vector<std::uint32_t>& v = buffers[slot];
  if (static_cast<Index>(v.size()) < words) v.resize(static_cast<std::size_t>(words));
  return v.data();
}

bool bf16_gemm(float* c, Index ldc, const float* a, Index lda, bool ta, const float* b, Index ldb,
               bool tb, Index m, Index k, Index n, bool add) {
  // One kernel for the whole product: slicing the inner size as the fp32 path does changed the
  // sums of libxsmm's bf16 kernels (Walker2d MDPO-Auto, --hidden 300,300 --batch-size 520) and
  // gained nothing at hidden 1024 (BM_SacUpdateSizedBf16: 62.5 ms against 58.2).
  const Index k2 = k + (k & 1);
  const libxsmm_blasint mm = m, nn = n, kk = k2, ld_a = m, ld_b = k2, ld_c = ldc;
  const float alpha = 1, beta = add ? 1.f : 0.f;
  const int flags = LIBXSMM_GEMM_FLAG_VNNI_A;
  const libxsmm_bsmmfunction kernel =
      libxsmm_bsmmdispatch(mm, nn, kk, &ld_a, &ld_b, &ld_c, &alpha, &beta, &flags, nullptr);
  if (!kernel) return false;
  // Each operand converted in one pass, a transposed one transposed in the same pass
  // (gemm_pack.hpp).
  std::uint32_t* av = bf16_scratch(0, m * k2 / 2);
  auto* bv = reinterpret_cast<std::uint16_t*>(bf16_scratch(1, k2 * n / 2));
  detail::bf16_vnni(av, a, lda, ta, m, k);
  detail::bf16_columns(bv, b, ldb, tb, k, n);
  kernel(reinterpret_cast<const libxsmm_bfloat16*>(av),
         reinterpret_cast<const libxsmm_bfloat16*>(bv), c);
  return true;
}

}  // namespace

bool detail::fast_gemm(float* c, Index ldc, const float* a, Index lda, bool ta, const float* b,
                       Index ldb, bool tb, Index m, Index k, Index n, bool add) {
  if (m == 0 || n == 0 || k == 0) return false;
  if (runs_in_bf16(k, n)) {
    return bf16_gemm(c, ldc, a, lda, ta, b, ldb, tb, m, k, n, add);
  }
  if (!g_fast || eigen_is_faster(ta, n)) return false;
  // Leading dimensions as they are; a transposed A is made a dense plain one first.
  const libxsmm_blasint nn = n, ld_a = ta ? m : lda, ld_b = ldb, ld_c = ldc;
  const float alpha = 1;
  const int flags = tb ? LIBXSMM_GEMM_FLAG_TRANS_B : LIBXSMM_GEMM_FLAG_NONE;
  auto kernel = [&](Index rows, Index depth, float beta) {
    const libxsmm_blasint mm = rows, kk = depth;
    return libxsmm_smmdispatch(mm, nn, kk, &ld_a, &ld_b, &ld_c, &alpha, &beta, &flags, nullptr);
  };
  // Every kernel found before any runs: without one, nothing is done and Eigen does it.
  if (!for_tiles(m, k, add, [&](Index r, Index d, float beta, Index, Index) {
        return kernel(r, d, beta) != nullptr;
      })) {
    return false;
  }
  const float* a_plain = ta ? untranspose_a(a, lda, m, k) : a;
  // Tile (i, p): rows i.. and columns p.. of A, rows p.. of op(B) (stored columns p.. if tb).
  return for_tiles(m, k, add, [&](Index r, Index d, float beta, Index i, Index p) {
    kernel(r, d, beta)(a_plain + i + p * ld_a, b + (tb ? p * ldb : p), c + i);
    return true;
  });
}
#else
bool detail::fast_gemm(float*, Index, const float*, Index, bool, const float*, Index, bool, Index,
                       Index, Index, bool) {
  return false;
}
#endif

bool detail::runs_in_bf16(Index k, Index n) {
#ifdef MDPO_HAVE_LIBXSMM
  return (g_precision == Precision::bf16 ||
          (g_precision == Precision::bf16_backward && g_in_backward)) &&
         bf16_pays(k, n);
#else
  (void)k;
  (void)n;
  return false;
#endif
}

}  // namespace mdpo::ad
