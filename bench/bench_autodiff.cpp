// linear (and linear_relu) forward + backward at batch 256, 256 -> 256, float, next to the raw
// Eigen GEMMs of the same shapes (x W, g W^T, x^T g), so the engine's overhead reads as a ratio.
#include <benchmark/benchmark.h>

#include "autodiff/autodiff.hpp"

namespace {

using mdpo::ad::Index;
using Mat = mdpo::ad::Matrix<float>;
constexpr Index kBatch = 256, kIn = 256, kOut = 256;
// Multiply-adds of the three products, two flops each.
constexpr double kFlops = 3.0 * 2.0 * kBatch * kIn * kOut;

void set_counters(benchmark::State& state) {
  state.counters["GFLOP/s"] = benchmark::Counter(
      kFlops, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
}

void BM_EigenGemms(benchmark::State& state) {
  Mat x = Mat::Random(kBatch, kIn), w = Mat::Random(kIn, kOut), g = Mat::Random(kBatch, kOut);
  Mat y(kBatch, kOut), dx(kBatch, kIn), dw(kIn, kOut);
  for (auto _ : state) {
    y.noalias() = x * w;
    dx.noalias() = g * w.transpose();
    dw.noalias() = x.transpose() * g;
    benchmark::DoNotOptimize(y.data());
    benchmark::DoNotOptimize(dx.data());
    benchmark::DoNotOptimize(dw.data());
    benchmark::ClobberMemory();
  }
  set_counters(state);
}
BENCHMARK(BM_EigenGemms);

// The engine: tape reset, input, linear forward, backward with a given cotangent (so that no
// loss op is timed), gradients into the parameter and the input.
// With state.range(0) = 1, linear_relu instead: what the ReLU costs beside the bias (the bias
// is added in one pass over the product's output, the ReLU in the same pass; its mask is one
// select over the adjoint, as no Debian GEMM library offers an allocation-free ReLU epilogue).
void BM_LinearForwardBackward(benchmark::State& state) {
  const bool relu = state.range(0) == 1;
  mdpo::ad::Param<float> w("w", kIn, kOut), b("b", 1, kOut), x("x", kBatch, kIn);
  w.value.setRandom();
  b.value.setRandom();
  x.value.setRandom();
  Mat g = Mat::Random(kBatch, kOut);
  mdpo::ad::Tape<float> tape;
  for (auto _ : state) {
    tape.reset();
    auto y = relu ? mdpo::ad::linear_relu(tape.param(x), tape.param(w), tape.param(b))
                  : mdpo::ad::linear(tape.param(x), tape.param(w), tape.param(b));
    tape.backward(y, g);
    benchmark::DoNotOptimize(w.grad.data());
    benchmark::ClobberMemory();
  }
  set_counters(state);
}
BENCHMARK(BM_LinearForwardBackward)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
