// Every distinct matrix product of a SAC and an MDPO-Auto update (Walker2d sizes, batch 256,
// hidden 256, float, column-major as the engine stores them), timed in one process with each
// GEMM library Debian has: Eigen, oneDNN matmul, OpenBLAS, BLIS and libxsmm (what the engine
// uses, autodiff/gemm.hpp), next to the core's fp32 FMA peak from a tight FMA loop. Prints a
// Markdown table of GFLOP/s (best of `rounds` rounds of `reps` calls, 1 thread; bf16 columns:
// bf16 inputs, f32 output) and, for oneDNN, the heap allocations of one execute() (the engine's
// step allocates nothing).
//
//   build/bench/bench_gemm [rounds=15] [reps=200]
//   build/bench/bench_gemm --peak     the FMA peak alone, as fma_peak_gflops=<x>
//
// OpenBLAS and BLIS both export cblas_sgemm, so each is dlopen'ed privately
// (RTLD_LOCAL | RTLD_DEEPBIND); a missing one is a '-' column.
#include <dlfcn.h>
#include <immintrin.h>

#include <omp.h>
#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dnnl.hpp>
#include <functional>
#include <memory>
#include <new>
#include <string>
#include <unordered_map>
#include <vector>

#include <libxsmm.h>

#include "autodiff/gemm_pack.hpp"

namespace {

std::atomic<long> g_allocations{0};
volatile float g_sink;

using Mat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;

// C (m x n) = op(A) op(B), op(A) m x k; ta: A is stored k x m; tb: B is stored n x k.
struct Shape {
  int m, k, n;
  bool ta, tb;
  std::string name() const {
    return std::to_string(m) + "x" + std::to_string(k) + "x" + std::to_string(n) +
           (ta ? " Aᵀ" : "") + (tb ? " Bᵀ" : "");
  }
};

struct Operands {
  Mat a, b, c;
  explicit Operands(const Shape& s)
      : a(s.ta ? Mat::Random(s.k, s.m) : Mat::Random(s.m, s.k)),
        b(s.tb ? Mat::Random(s.n, s.k) : Mat::Random(s.k, s.n)),
        c(Mat::Zero(s.m, s.n)) {}
};

double best_seconds(const std::function<void()>& f, int rounds, int reps) {
  f();  // warm-up: JIT, packing buffers, caches
  double best = 1e30;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) f();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, s / reps);
  }
  return best;
}

// ---- libraries: each returns the call to time, or an empty function if unavailable ----

std::function<void()> eigen(const Shape& s, Operands& o) {
  if (s.ta) return [&] { o.c.noalias() = o.a.transpose() * o.b; };
  if (s.tb) return [&] { o.c.noalias() = o.a * o.b.transpose(); };
  return [&] { o.c.noalias() = o.a * o.b; };
}

using CblasSgemm = void (*)(int, int, int, int, int, int, float, const float*, int, const float*,
                            int, float, float*, int);
constexpr int kColMajor = 102, kNoTrans = 111, kTrans = 112;

struct Cblas {
  CblasSgemm sgemm = nullptr;
  explicit Cblas(const char* path, const char* set_threads) {
    void* h = dlopen(path, RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND);
    if (!h) return;
    sgemm = reinterpret_cast<CblasSgemm>(dlsym(h, "cblas_sgemm"));
    if (auto f = reinterpret_cast<void (*)(int)>(dlsym(h, set_threads))) f(1);
  }
  std::function<void()> call(const Shape& s, Operands& o) const {
    if (!sgemm) return {};
    return [f = sgemm, s, &o] {
      f(kColMajor, s.ta ? kTrans : kNoTrans, s.tb ? kTrans : kNoTrans, s.m, s.n, s.k, 1.f,
        o.a.data(), static_cast<int>(o.a.rows()), o.b.data(), static_cast<int>(o.b.rows()), 0.f,
        o.c.data(), s.m);
    };
  }
};

// oneDNN matmul on the column-major buffers, described by strides; the primitive is created
// once, the memory objects too (execute only reads their handles).
struct Onednn {
  dnnl::engine eng{dnnl::engine::kind::cpu, 0};
  dnnl::stream strm{eng};
  struct Prim {
    dnnl::matmul mm;
    std::unordered_map<int, dnnl::memory> args;
    std::string impl;
  };
  std::vector<std::unique_ptr<Prim>> keep;

  Prim* make(const Shape& s, Operands& o, dnnl::memory::data_type wt) {
    using dt = dnnl::memory::data_type;
    using dims = dnnl::memory::dims;
    const long m = s.m, k = s.k, n = s.n;
    // oneDNN's fast kernels want a dense row-major destination. Column-major C (m x n) is
    // row-major Cᵀ (n x m) = op(B)ᵀ op(A)ᵀ, so B is the source and A the weights.
    dnnl::memory::desc a_md(dims{n, k}, wt, s.tb ? dims{1, n} : dims{k, 1});  // op(B)ᵀ
    dnnl::memory::desc b_md(dims{k, m}, wt, s.ta ? dims{1, k} : dims{m, 1});  // op(A)ᵀ
    dnnl::memory::desc c_md(dims{n, m}, dt::f32, dims{m, 1});
    dnnl::primitive_attr attr;
    attr.set_scratchpad_mode(dnnl::scratchpad_mode::user);
    auto pd = dnnl::matmul::primitive_desc(dnnl::matmul::desc(a_md, b_md, c_md), attr, eng);
    auto p = std::make_unique<Prim>();
    p->mm = dnnl::matmul(pd);
    p->impl = pd.impl_info_str();
    if (wt == dt::f32) {
      p->args[DNNL_ARG_SRC] = dnnl::memory(a_md, eng, o.b.data());
      p->args[DNNL_ARG_WEIGHTS] = dnnl::memory(b_md, eng, o.a.data());
    } else {  // bf16 copies of the operands (the conversion is not timed)
      p->args[DNNL_ARG_SRC] = dnnl::memory(a_md, eng);
      p->args[DNNL_ARG_WEIGHTS] = dnnl::memory(b_md, eng);
      to_bf16(o.b, p->args[DNNL_ARG_SRC]);
      to_bf16(o.a, p->args[DNNL_ARG_WEIGHTS]);
    }
    p->args[DNNL_ARG_DST] = dnnl::memory(c_md, eng, o.c.data());
    p->args[DNNL_ARG_SCRATCHPAD] = dnnl::memory(pd.scratchpad_desc(), eng);
    keep.push_back(std::move(p));
    return keep.back().get();
  }
  static void to_bf16(const Mat& x, dnnl::memory& m) {
    auto* out = static_cast<std::uint16_t*>(m.get_data_handle());
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      std::uint32_t bits;
      std::memcpy(&bits, x.data() + i, 4);
      out[i] = static_cast<std::uint16_t>((bits + 0x7fff + ((bits >> 16) & 1)) >> 16);
    }
  }
  std::function<void()> call(const Shape& s, Operands& o, dnnl::memory::data_type wt,
                             std::string* impl) {
    Prim* p = nullptr;
    try {
      p = make(s, o, wt);
    } catch (const dnnl::error&) {
      return {};
    }
    *impl = p->impl;
    return [this, p] {
      p->mm.execute(strm, p->args);
      strm.wait();
    };
  }
};

// libxsmm: one JIT kernel for the whole product (column-major). Its kernels take no transposed
// A; a transposed operand is copied into its plain layout first (libxsmm_otrans, timed).
std::function<void()> xsmm(const Shape& s, Operands& o) {
  const libxsmm_blasint m = s.m, n = s.n, k = s.k, lda = s.m, ldb = s.k, ldc = s.m;
  const float alpha = 1, beta = 0;
  auto f = libxsmm_smmdispatch(m, n, k, &lda, &ldb, &ldc, &alpha, &beta, nullptr, nullptr);
  if (!f) return {};
  auto at = std::make_shared<Mat>(s.m, s.k), bt = std::make_shared<Mat>(s.k, s.n);
  return [=, &o] {
    const float* a = o.a.data();
    const float* b = o.b.data();
    if (s.ta) {
      libxsmm_otrans(at->data(), a, sizeof(float), s.k, s.m, s.k, s.m);  // k x m -> m x k
      a = at->data();
    }
    if (s.tb) {
      libxsmm_otrans(bt->data(), b, sizeof(float), s.n, s.k, s.n, s.k);  // n x k -> k x n
      b = bt->data();
    }
    f(a, b, o.c.data());
  };
}

// libxsmm with bf16 inputs and f32 output (its kernels for avx512_bf16 take A in the "VNNI"
// layout: pairs of k rows interleaved, which libxsmm calls LIBXSMM_GEMM_FLAG_VNNI_A); plain
// products only, operands converted before timing.
std::function<void()> xsmm_bf16(const Shape& s, Operands& o) {
  if (s.ta || s.tb || s.k % 2) return {};
  const libxsmm_blasint m = s.m, n = s.n, k = s.k, lda = s.m, ldb = s.k, ldc = s.m;
  const float alpha = 1, beta = 0;
  const int flags = LIBXSMM_GEMM_FLAG_VNNI_A;
  auto f = libxsmm_bsmmdispatch(m, n, k, &lda, &ldb, &ldc, &alpha, &beta, &flags, nullptr);
  if (!f) return {};
  auto bf = [](float x) {
    std::uint32_t b;
    std::memcpy(&b, &x, 4);
    return static_cast<libxsmm_bfloat16>((b + 0x7fff + ((b >> 16) & 1)) >> 16);
  };
  auto a = std::make_shared<std::vector<libxsmm_bfloat16>>(s.m * s.k);
  auto b = std::make_shared<std::vector<libxsmm_bfloat16>>(s.k * s.n);
  for (int kk = 0; kk < s.k; ++kk)  // VNNI: element (i, kk) at ((kk / 2) * m + i) * 2 + kk % 2
    for (int i = 0; i < s.m; ++i) (*a)[((kk / 2) * s.m + i) * 2 + kk % 2] = bf(o.a(i, kk));
  for (int j = 0; j < s.n; ++j)
    for (int kk = 0; kk < s.k; ++kk) (*b)[j * s.k + kk] = bf(o.b(kk, j));
  return [=, &o] { f(a->data(), b->data(), o.c.data()); };
}

// The fp32 FMA peak of one core: independent FMA chains on the widest vectors it has, fully
// unrolled so that they stay in registers (a rolled loop keeps them in memory: a third of it).
__attribute__((target("avx512f"), noinline)) double fma_peak_avx512() {
  const long iters = 50'000'000;
  __m512 acc[16];
  for (auto& a : acc) a = _mm512_set1_ps(0.f);
  const __m512 x = _mm512_set1_ps(1.0000001f), y = _mm512_set1_ps(0.9999999f);
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < iters; ++i) {
    _Pragma("GCC unroll 16") for (auto& a : acc) a = _mm512_fmadd_ps(a, x, y);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  float sink[16];
  for (int i = 1; i < 16; ++i) acc[0] = _mm512_add_ps(acc[0], acc[i]);
  _mm512_storeu_ps(sink, acc[0]);
  g_sink = sink[0];  // the chains stay live
  return 16.0 * 16 * 2 * iters / s / 1e9;
}

__attribute__((target("avx2,fma"), noinline)) double fma_peak_avx2() {
  const long iters = 50'000'000;
  __m256 acc[12];
  for (auto& a : acc) a = _mm256_set1_ps(0.f);
  const __m256 x = _mm256_set1_ps(1.0000001f), y = _mm256_set1_ps(0.9999999f);
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < iters; ++i) {
    _Pragma("GCC unroll 16") for (auto& a : acc) a = _mm256_fmadd_ps(a, x, y);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  float sink[8];
  for (int i = 1; i < 12; ++i) acc[0] = _mm256_add_ps(acc[0], acc[i]);
  _mm256_storeu_ps(sink, acc[0]);
  g_sink = sink[0];
  return 12.0 * 8 * 2 * iters / s / 1e9;
}

std::vector<Shape> update_shapes() {
  // Obs 17, action 6, critic input 23, hidden 256, batch 256: forward x W, backward g Wᵀ and
  // xᵀ g of every layer (bench_update's lists, distinct).
  const int B = 256, H = 256;
  std::vector<Shape> v;
  for (int in : {17, 23}) {
    v.push_back({B, in, H, false, false});  // first layer forward
    v.push_back({in, B, H, true, false});   // its dW
    v.push_back({B, H, in, false, true});   // dx (the action's gradient through Q)
  }
  v.push_back({B, H, H, false, false});  // hidden layer forward
  v.push_back({H, B, H, true, false});   // its dW
  v.push_back({B, H, H, false, true});   // its dx
  for (int out : {1, 6}) {
    v.push_back({B, H, out, false, false});  // head forward
    v.push_back({H, B, out, true, false});   // its dW
    v.push_back({B, out, H, false, true});   // its dx
  }
  return v;
}

}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// GCC 12 pairs a free() with the operator new it inlines and warns, not seeing that this
// operator new is malloc; the pairing is right, so the warning is silenced here alone.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IONBF, 0);
  __builtin_cpu_init();
  const bool avx512 = __builtin_cpu_supports("avx512f");
  if (argc > 1 && std::string(argv[1]) == "--peak") {  // for bench/compare: the peak alone
    std::printf("fma_peak_gflops=%.1f\n", avx512 ? fma_peak_avx512() : fma_peak_avx2());
    return 0;
  }
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 15, reps = argc > 2 ? std::atoi(argv[2]) : 200;
  Eigen::setNbThreads(1);
  omp_set_num_threads(1);  // oneDNN (Debian's is built on OpenMP) and BLIS-OpenMP
  libxsmm_init();
  const Cblas openblas("/usr/lib/x86_64-linux-gnu/openblas-pthread/libopenblas.so.0",
                       "openblas_set_num_threads");
  const Cblas blis("/usr/lib/x86_64-linux-gnu/libblis.so.4", "bli_thread_set_num_threads");
  Onednn dnnl;

  const double peak = avx512 ? fma_peak_avx512() : fma_peak_avx2();
  std::printf("fp32 FMA peak, 1 core (%s, independent chains in registers): %.1f GFLOP/s\n\n",
              avx512 ? "AVX-512" : "AVX2", peak);
  std::printf(
      "| product m x k x n | Eigen | oneDNN f32 | OpenBLAS | BLIS | libxsmm | oneDNN bf16 "
      "| libxsmm bf16 |\n|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> impls;
  long dnnl_allocs = -1;
  for (const Shape& s : update_shapes()) {
    Operands o(s);
    const double flop = 2.0 * s.m * s.k * s.n;
    std::string impl_f32, impl_bf16;
    const std::vector<std::function<void()>> calls = {
        eigen(s, o),         dnnl.call(s, o, dnnl::memory::data_type::f32, &impl_f32),
        openblas.call(s, o), blis.call(s, o),
        xsmm(s, o),          dnnl.call(s, o, dnnl::memory::data_type::bf16, &impl_bf16),
        xsmm_bf16(s, o)};
    std::printf("| %s |", s.name().c_str());
    calls[0]();
    const Mat want = o.c;
    for (std::size_t i = 0; i < calls.size(); ++i) {
      const auto& f = calls[i];
      if (f) {
        o.c.setZero();
        f();
        // bf16 inputs: 8 bits of mantissa, so a relative error of k * 2^-8 at worst.
        const double err = (o.c - want).cwiseAbs().maxCoeff() / want.cwiseAbs().maxCoeff();
        if (err > (i >= 5 ? 0.05 : 1e-4)) {
          std::printf(" wrong (%.1e) |", err);
          continue;
        }
        std::printf(" %.1f |", flop / best_seconds(f, rounds, reps) / 1e9);
      } else {
        std::printf(" – |");
      }
    }
    std::printf("\n");
    impls.push_back(s.name() + ": f32 " + impl_f32 + ", bf16 " + impl_bf16);
    if (calls[1] && dnnl_allocs < 0) {
      const long before = g_allocations;
      calls[1]();
      dnnl_allocs = g_allocations - before;
    }
  }
  std::printf("\noneDNN implementations:\n");
  for (const auto& s : impls) std::printf("  %s\n", s.c_str());
  std::printf("oneDNN heap allocations per matmul execute(): %ld\n", dnnl_allocs);
  // The copy a transposed operand costs (autodiff/gemm_pack.hpp against libxsmm's own).
  const Mat in = Mat::Random(256, 256);
  Mat out(256, 256);
  const double tiles =
      best_seconds([&] { mdpo::ad::detail::transpose(out.data(), 256, in.data(), 256, 256, 256); },
                   rounds, reps);
  const double otrans = best_seconds(
      [&] { libxsmm_otrans(out.data(), in.data(), sizeof(float), 256, 256, 256, 256); }, rounds,
      reps);
  std::printf("256 x 256 float transpose: mdpo %.1f us, libxsmm_otrans %.1f us\n", tiles * 1e6,
              otrans * 1e6);
  return 0;
}
