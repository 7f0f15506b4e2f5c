#include "autodiff/gemm.hpp"

#include <vector>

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

// Where Eigen wins (bench_gemm, 1 thread): a single output column (a matrix-vector product), and
// Aᵀ B with few output columns, where the copy of A costs more than the product saves.
bool eigen_is_faster(bool ta, Index n) { return n < 2 || (ta && n < 16); }

}  // namespace

bool detail::fast_gemm(float* c, Index ldc, const float* a, Index lda, bool ta, const float* b,
                       Index ldb, bool tb, Index m, Index k, Index n, bool add) {
  if (!g_fast || m == 0 || n == 0 || k == 0 || eigen_is_faster(ta, n)) return false;
  // Leading dimensions as they are; a transposed operand is made a dense plain one first.
  const libxsmm_blasint mm = m, nn = n, kk = k, ld_a = ta ? m : lda, ld_b = tb ? k : ldb,
                        ld_c = ldc;
  const float alpha = 1, beta = add ? 1.f : 0.f;
  const libxsmm_smmfunction kernel =
      libxsmm_smmdispatch(mm, nn, kk, &ld_a, &ld_b, &ld_c, &alpha, &beta, nullptr, nullptr);
  if (!kernel) return false;
  if (ta) {  // stored k x m (leading dimension lda) -> m x k
    float* t = transpose_scratch(0, m * k);
    libxsmm_otrans(t, a, sizeof(float), k, m, lda, m);
    a = t;
  }
  if (tb) {  // stored n x k -> k x n
    float* t = transpose_scratch(1, k * n);
    libxsmm_otrans(t, b, sizeof(float), n, k, ldb, k);
    b = t;
  }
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
