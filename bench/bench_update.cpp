// One full gradient step of SAC and of MDPO-Auto at Walker2d sizes (obs 17, action 6, two
// hidden layers of 256, batch 256, float), replay sampling and noise included, each next to the
// sum of its products alone through ad::product (libxsmm or Eigen, as the update runs them): the
// roofline this engine can reach; and each with every product on Eigen (the baseline of gemm.hpp).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "autodiff/threads.hpp"
#include "nn/adam.hpp"
#include "rl/algorithms.hpp"
#include "rl/replay_buffer.hpp"

namespace {

using mdpo::ad::Index;
using Mat = mdpo::ad::Matrix<float>;
constexpr Index kObs = 17, kAct = 6, kHidden = 256, kBatch = 256;

// A full replay buffer of `size` random transitions (100k by default) of these sizes.
mdpo::rl::ReplayBuffer filled_buffer(Index obs_dim, Index act_dim, Index size = 100000) {
  mdpo::rl::ReplayBuffer buffer(size, obs_dim, act_dim);
  mdpo::nn::Rng rng(1);
  std::vector<double> obs(static_cast<std::size_t>(obs_dim)), next(obs.size());
  std::vector<float> act(static_cast<std::size_t>(act_dim));
  for (Index k = 0; k < size; ++k) {
    for (double& o : obs) o = rng.normal();
    for (double& o : next) o = rng.normal();
    for (float& a : act) a = static_cast<float>(rng.uniform(-1, 1));
    buffer.add(obs.data(), act.data(), rng.normal(), next.data(), k % 500 == 0, false);
  }
  return buffer;
}

void run_updates(benchmark::State& state, bool sac, Index obs_dim = kObs, Index act_dim = kAct,
                 Index hidden = kHidden, Index batch_size = kBatch, int threads = -1) {
  mdpo::ad::set_threads(threads > 0 ? threads : static_cast<int>(state.range(0)));
  const mdpo::rl::ReplayBuffer buffer = filled_buffer(obs_dim, act_dim);
  mdpo::rl::AgentConfig c;
  c.obs_dim = obs_dim;
  c.act_dim = act_dim;
  c.hidden = {hidden, hidden};
  auto agent = sac ? mdpo::rl::make_sac(c, 0) : mdpo::rl::make_mdpo(c, 0);
  mdpo::nn::Rng rng(2);
  mdpo::rl::Batch<float> batch;
  Mat eps(batch_size, act_dim), eps_next(batch_size, act_dim);
  for (auto _ : state) {
    buffer.sample(rng, batch_size, false, batch);
    rng.fill_normal(eps);
    rng.fill_normal(eps_next);
    benchmark::DoNotOptimize(agent->update(batch, eps, eps_next));
  }
}

// One SAC update on 1 thread at other sizes: args obs, action, hidden, batch (bench/scaling
// runs the same grid in PyTorch).
void BM_SacUpdateSized(benchmark::State& state) {
  run_updates(state, true, state.range(0), state.range(1), state.range(2), state.range(3), 1);
}
void BM_SacUpdateSizedEigen(benchmark::State& state) {
  mdpo::ad::set_fast_gemm(false);
  BM_SacUpdateSized(state);
  mdpo::ad::set_fast_gemm(true);
}

// One batch of 256 from a full buffer of Walker2d's sizes, of arg transitions: at 1M (172 MB, a
// paper run's buffer at its end) every row misses the cache.
void BM_ReplaySample(benchmark::State& state) {
  const mdpo::rl::ReplayBuffer buffer = filled_buffer(kObs, kAct, state.range(0));
  mdpo::nn::Rng rng(2);
  mdpo::rl::Batch<float> batch;
  for (auto _ : state) {
    buffer.sample(rng, kBatch, false, batch);
    benchmark::DoNotOptimize(batch.obs.data());
  }
}

// zero_grad and one Adam step over the twin critics' parameters at Walker2d sizes (2 x 72,449
// floats), their gradients refilled between steps from a fixed copy (as a backward would write
// them; the copy is timed too, being no more than what a backward's products write).
void BM_AdamStep(benchmark::State& state) {
  std::vector<mdpo::ad::Param<float>> params;
  for (int q = 0; q < 2; ++q) {
    for (auto [rows, cols] : {std::pair<Index, Index>{kObs + kAct, kHidden},
                              {1, kHidden},
                              {kHidden, kHidden},
                              {1, kHidden},
                              {kHidden, 1},
                              {1, 1}}) {
      params.emplace_back(std::to_string(params.size()), rows, cols);
    }
  }
  mdpo::nn::ParameterSet<float> set;
  std::vector<Mat> grads;
  for (auto& p : params) {
    p.value.setRandom();
    grads.push_back(Mat::Random(p.value.rows(), p.value.cols()));
    set.add(p);
  }
  mdpo::nn::Adam<float> adam(set);
  for (auto _ : state) {
    adam.zero_grad();
    for (std::size_t i = 0; i < params.size(); ++i) params[i].grad += grads[i];
    adam.step();
    benchmark::DoNotOptimize(params[0].value.data());
  }
}

void BM_SacUpdate(benchmark::State& state) { run_updates(state, true); }
void BM_MdpoAutoUpdate(benchmark::State& state) { run_updates(state, false); }
// The same with every product on Eigen (libxsmm off): the baseline of autodiff/gemm.hpp.
void BM_SacUpdateEigen(benchmark::State& state) {
  mdpo::ad::set_fast_gemm(false);
  run_updates(state, true);
  mdpo::ad::set_fast_gemm(true);
}
void BM_MdpoAutoUpdateEigen(benchmark::State& state) {
  mdpo::ad::set_fast_gemm(false);
  run_updates(state, false);
  mdpo::ad::set_fast_gemm(true);
}
// The same in --precision bf16 (skipped on a CPU without AVX-512 BF16 or AMX).
void run_bf16(benchmark::State& state, bool sac,
              mdpo::ad::Precision p = mdpo::ad::Precision::bf16) {
  std::string why;
  if (!mdpo::ad::bf16_supported(&why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  mdpo::ad::set_precision(p);
  run_updates(state, sac);
  mdpo::ad::set_precision(mdpo::ad::Precision::fp32);
}
void BM_SacUpdateBf16(benchmark::State& state) { run_bf16(state, true); }
// --precision bf16-backward: only the backward sweep's products in bf16.
void BM_SacUpdateBf16Backward(benchmark::State& state) {
  run_bf16(state, true, mdpo::ad::Precision::bf16_backward);
}
// The sized updates in bf16 (same args as BM_SacUpdateSized).
void BM_SacUpdateSizedBf16(benchmark::State& state) {
  if (!mdpo::ad::bf16_supported()) {
    state.SkipWithError("no bf16 on this CPU");
    return;
  }
  mdpo::ad::set_precision(mdpo::ad::Precision::bf16);
  BM_SacUpdateSized(state);
  mdpo::ad::set_precision(mdpo::ad::Precision::fp32);
}
void BM_MdpoAutoUpdateBf16(benchmark::State& state) { run_bf16(state, false); }

// The products of one SAC update (SB3 order), as (rows, depth, cols) of C = A B, each in the
// orientation the engine runs it (A^T or B^T where the backward takes a transpose).
struct Gemm {
  Index m, k, n;
  bool ta, tb;
};

// Appends the products of the update's parts: forward passes, backward passes that need the
// weights' gradients (trained) or only the input's (frozen critics).
class GemmList {
 public:
  std::vector<Gemm> g;
  // An MLP obs_in -> h -> h -> out (heads: two outputs of `out` each, e.g. mu and log_std).
  void forward(Index in, Index out, int heads = 1) {
    product(kBatch, in, kHidden);
    product(kBatch, kHidden, kHidden);
    for (int i = 0; i < heads; ++i) product(kBatch, kHidden, out);
  }
  // Its backward; input_grad: also the gradient of the network's input (an action).
  void backward(Index in, Index out, bool weights, bool input_grad, int heads = 1) {
    for (int i = 0; i < heads; ++i) layer_backward(kHidden, out, weights, true);
    layer_backward(kHidden, kHidden, weights, true);
    layer_backward(in, kHidden, weights, input_grad);
  }

 private:
  void product(Index m, Index k, Index n, bool ta = false, bool tb = false) {
    g.push_back({m, k, n, ta, tb});
  }
  void layer_backward(Index in, Index out, bool weights, bool input_grad) {
    if (weights) product(in, kBatch, out, true, false);     // dW = x^T g
    if (input_grad) product(kBatch, out, in, false, true);  // dx = g W^T
  }
};

constexpr Index kCriticIn = kObs + kAct;

std::vector<Gemm> sac_update_gemms() {
  GemmList l;
  l.forward(kObs, kAct, 2);                             // the sample at s
  l.forward(kObs, kAct, 2);                             // a' at s' (no gradient)
  for (int q = 0; q < 2; ++q) l.forward(kCriticIn, 1);  // the targets at (s', a')
  for (int q = 0; q < 2; ++q) {                         // Q_j(s, a), trained
    l.forward(kCriticIn, 1);
    l.backward(kCriticIn, 1, true, false);
  }
  for (int q = 0; q < 2; ++q) {  // Q_j(s, a~), frozen: gradients to the action only
    l.forward(kCriticIn, 1);
    l.backward(kCriticIn, 1, false, true);
  }
  l.backward(kObs, kAct, true, false, 2);  // the actor's
  return l.g;
}

std::vector<Gemm> mdpo_update_gemms() {
  GemmList l;
  l.forward(kObs, kAct, 2);  // the sample at s
  l.forward(kObs, kAct, 2);  // pi_k at s
  l.forward(kCriticIn, 1);   // Q1(s, a~) in the policy loss, frozen
  l.backward(kCriticIn, 1, false, true);
  l.forward(kObs, 1);            // V_target(s')
  l.forward(kCriticIn, 1);       // Q2(s, a~) in the V target (its Q1 is the policy loss's)
  for (int q = 0; q < 2; ++q) {  // Q_j(s, a), trained
    l.forward(kCriticIn, 1);
    l.backward(kCriticIn, 1, true, false);
  }
  l.forward(kObs, 1);  // V(s), trained
  l.backward(kObs, 1, true, false);
  l.backward(kObs, kAct, true, false, 2);  // the actor's
  return l.g;
}

void run_gemms(benchmark::State& state, const std::vector<Gemm>& gemms) {
  mdpo::ad::set_threads(static_cast<int>(state.range(0)));
  std::vector<Mat> a, b, c;
  double flops = 0;
  for (const Gemm& x : gemms) {
    a.push_back(x.ta ? Mat::Random(x.k, x.m) : Mat::Random(x.m, x.k));
    b.push_back(x.tb ? Mat::Random(x.n, x.k) : Mat::Random(x.k, x.n));
    c.push_back(Mat::Zero(x.m, x.n));
    flops += 2.0 * static_cast<double>(x.m * x.k * x.n);
  }
  for (auto _ : state) {
    for (std::size_t i = 0; i < gemms.size(); ++i) {
      const Gemm& x = gemms[i];
      // The engine's own product: whole, or split by columns over the threads.
      if (x.ta) {
        mdpo::ad::product(c[i], a[i].transpose(), b[i], false);
      } else if (x.tb) {
        mdpo::ad::product(c[i], a[i], b[i].transpose(), false);
      } else {
        mdpo::ad::product(c[i], a[i], b[i], false);
      }
      benchmark::DoNotOptimize(c[i].data());
    }
    benchmark::ClobberMemory();
  }
  state.counters["MFLOP"] = flops / 1e6;
  state.counters["GFLOP/s"] = benchmark::Counter(
      flops, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
}

void BM_SacGemmRoofline(benchmark::State& state) { run_gemms(state, sac_update_gemms()); }
void BM_SacGemmRooflineBf16(benchmark::State& state) {
  if (!mdpo::ad::bf16_supported()) {
    state.SkipWithError("no bf16 on this CPU");
    return;
  }
  mdpo::ad::set_precision(mdpo::ad::Precision::bf16);
  run_gemms(state, sac_update_gemms());
  mdpo::ad::set_precision(mdpo::ad::Precision::fp32);
}
void BM_SacGemmRooflineEigen(benchmark::State& state) {
  mdpo::ad::set_fast_gemm(false);
  run_gemms(state, sac_update_gemms());
  mdpo::ad::set_fast_gemm(true);
}

// Each distinct product of one SAC update alone, repeated on the same operands (hot cache), on
// 1 thread: where the roofline's time goes. The counter `count` is how often the update runs it.
void BM_SacGemmShape(benchmark::State& state, Gemm x, int count, bool bf16) {
  mdpo::ad::set_threads(1);
  if (bf16 && !mdpo::ad::bf16_supported()) {
    state.SkipWithError("no bf16 on this CPU");
    return;
  }
  mdpo::ad::set_precision(bf16 ? mdpo::ad::Precision::bf16 : mdpo::ad::Precision::fp32);
  Mat a = x.ta ? Mat::Random(x.k, x.m) : Mat::Random(x.m, x.k);
  Mat b = x.tb ? Mat::Random(x.n, x.k) : Mat::Random(x.k, x.n);
  Mat c = Mat::Zero(x.m, x.n);
  for (auto _ : state) {
    if (x.ta) {
      mdpo::ad::product(c, a.transpose(), b, true);
    } else if (x.tb) {
      mdpo::ad::product(c, a, b.transpose(), true);
    } else {
      mdpo::ad::product(c, a, b, true);
    }
    benchmark::DoNotOptimize(c.data());
  }
  mdpo::ad::set_precision(mdpo::ad::Precision::fp32);
  state.counters["count"] = count;
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * static_cast<double>(x.m * x.k * x.n),
                                                 benchmark::Counter::kIsIterationInvariantRate,
                                                 benchmark::Counter::kIs1000);
}

int register_shapes() {
  std::vector<std::pair<Gemm, int>> distinct;
  for (const Gemm& x : sac_update_gemms()) {
    auto same = [&](const std::pair<Gemm, int>& d) {
      return d.first.m == x.m && d.first.k == x.k && d.first.n == x.n && d.first.ta == x.ta &&
             d.first.tb == x.tb;
    };
    auto it = std::find_if(distinct.begin(), distinct.end(), same);
    if (it == distinct.end()) {
      distinct.push_back({x, 1});
    } else {
      ++it->second;
    }
  }
  for (const auto& [x, count] : distinct) {
    const std::string name = "BM_SacGemmShape/" + std::to_string(x.m) + "x" + std::to_string(x.k) +
                             "x" + std::to_string(x.n) + (x.ta ? "_At" : "") + (x.tb ? "_Bt" : "");
    for (bool bf16 : {false, true}) {
      benchmark::RegisterBenchmark((name + (bf16 ? "_bf16" : "")).c_str(), BM_SacGemmShape, x,
                                   count, bf16)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  return 0;
}
const int shapes_registered = register_shapes();
void BM_MdpoAutoGemmRoofline(benchmark::State& state) { run_gemms(state, mdpo_update_gemms()); }

// The argument is the thread count.
// The sizes of bench/scaling: obs, action, hidden, batch.
void sized_args(benchmark::internal::Benchmark* b) {
  for (const auto& a : std::vector<std::vector<std::int64_t>>{{17, 6, 64, 256},
                                                              {17, 6, 256, 256},
                                                              {17, 6, 1024, 256},
                                                              {17, 6, 256, 64},
                                                              {17, 6, 256, 1024},
                                                              {376, 17, 256, 256}}) {
    b->Args(a);
  }
}

BENCHMARK(BM_SacGemmRoofline)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SacGemmRooflineBf16)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SacGemmRooflineEigen)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplaySample)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AdamStep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SacUpdate)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SacUpdateEigen)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SacUpdateBf16)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SacUpdateBf16Backward)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SacUpdateSized)->Apply(sized_args)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SacUpdateSizedBf16)->Apply(sized_args)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SacUpdateSizedEigen)
    ->Args({17, 6, 1024, 256})
    ->Args({17, 6, 256, 1024})
    ->Args({376, 17, 256, 256})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MdpoAutoGemmRoofline)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MdpoAutoUpdate)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MdpoAutoUpdateEigen)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MdpoAutoUpdateBf16)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
