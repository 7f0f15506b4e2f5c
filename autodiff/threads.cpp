#include "autodiff/threads.hpp"

#include <stdexcept>
#include <string>

namespace mdpo::ad {

namespace {
int g_threads = 1;
// Eigen never splits a product itself (its default would be every OpenMP thread): a product
// runs whole on the calling thread, or as column blocks (ad::product).
const bool kEigenSingleThreaded = (Eigen::setNbThreads(1), true);
}  // namespace

void set_threads(int n) {
  if (n < 1) {
    throw std::invalid_argument("set_threads: need at least 1 thread, got " + std::to_string(n));
  }
  g_threads = n;
}

int threads() { return g_threads; }

int detail::product_blocks(Index m, Index k, Index n) {
  (void)kEigenSingleThreaded;
  if (g_threads == 1) return 1;
  const double work = static_cast<double>(m) * static_cast<double>(k) * static_cast<double>(n);
  if (work < kMinParallelWork) return 1;
  // libxsmm's bf16 kernels sum some row counts differently for a different column count
  // (measured, 1 against 2 column blocks of 64: 136, 200, 264, 520 and 528 rows differ; 256,
  // 272, 280, 288, 300 do not), so a bf16 product runs whole: the same bits on any thread count.
  if (runs_in_bf16(k, n)) return 1;
  const Index by_columns = n / 32;
  return static_cast<int>(std::max<Index>(1, std::min<Index>(g_threads, by_columns)));
}

}  // namespace mdpo::ad
