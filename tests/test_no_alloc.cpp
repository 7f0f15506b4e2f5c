// After the first step, building and differentiating a graph of the same shape again performs
// no heap allocation: not in the tape, not in the ops, not in Eigen's matrix products.
//
// This binary replaces the global operator new and the malloc family with counting versions
// that forward to glibc's own (__libc_*), so every allocation of the process is seen, Eigen's
// aligned_malloc included.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "autodiff/autodiff.hpp"
#include "autodiff/threads.hpp"
#include "nn/adam.hpp"
#include "nn/layers.hpp"
#include "rl/algorithms.hpp"
#include "rl/replay_buffer.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<bool> counting{false};
std::atomic<long> mallocs{0};
std::atomic<long> news{0};
void count(std::atomic<long>& c) {
  if (counting.load(std::memory_order_relaxed)) c.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) {
  count(mallocs);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  count(mallocs);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  count(mallocs);
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t align, std::size_t n) {
  count(mallocs);
  return __libc_memalign(align, n);
}
void* memalign(std::size_t align, std::size_t n) {
  count(mallocs);
  return __libc_memalign(align, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) {
  count(mallocs);
  *out = __libc_memalign(align, n);
  return *out ? 0 : ENOMEM;
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t n) {
  count(news);
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  count(news);
  if (void* p = __libc_memalign(static_cast<std::size_t>(a), n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace mdpo::ad {
namespace {

struct Counted {
  long mallocs, news;
};

template <class F>
Counted allocations_of(F f) {
  mallocs = 0;
  news = 0;
  counting = true;
  f();
  counting = false;
  return {mallocs.load(), news.load()};
}

// Parameters of a policy and a critic at Walker2d sizes (obs 17, action 6, hidden 256).
struct Net {
  explicit Net(std::vector<Index> sizes) {
    for (std::size_t i = 0; i + 1 < sizes.size(); ++i) {
      w.emplace_back("w", sizes[i], sizes[i + 1]);
      b.emplace_back("b", 1, sizes[i + 1]);
      w.back().value.setRandom();
      w.back().value *= 0.1f;
    }
  }
  Var<float> hidden(Tape<float>& t, Var<float> x, std::size_t layers) {
    for (std::size_t i = 0; i < layers; ++i) x = linear_relu(x, t.param(w[i]), t.param(b[i]));
    return x;
  }
  std::vector<Param<float>> w, b;
};

// One SAC-shaped step touching every op of the engine, forward and backward.
struct Step {
  Net actor{{17, 256, 256, 6}}, log_std_head{{256, 6}}, critic{{23, 256, 256, 1}};
  Matrix<float> obs = Matrix<float>::Random(256, 17), eps = Matrix<float>::Random(256, 6);
  Matrix<float> reward = Matrix<float>::Random(256, 1);
  Tape<float> tape;

  void operator()() {
    Tape<float>& t = tape;
    t.reset();
    Var<float> h = actor.hidden(t, t.input(obs), 2);
    Var<float> mu = linear(h, t.param(actor.w[2]), t.param(actor.b[2]));
    Var<float> log_std =
        clamp(linear(h, t.param(log_std_head.w[0]), t.param(log_std_head.b[0])), -20.0f, 2.0f);
    Var<float> u = mu + exp(log_std) * t.input(eps);
    Var<float> logp = row_sum(tanh_gaussian_log_prob(u, mu, log_std));
    Var<float> a = tanh(u);
    Var<float> q = matmul(critic.hidden(t, concat_cols(t.input(obs), a), 2), t.param(critic.w[2])) +
                   t.param(critic.b[2]);
    Var<float> q2 = maximum(minimum(q, q * 0.9f), stop_gradient(q) - 1.0f);
    Var<float> target = t.input(reward) + 0.99f * stop_gradient(q2);
    Var<float> td = mean(square(q2 - target)) / 2.0f;
    Var<float> extra = sum(sqrt(softplus(slice_cols(u, 1, 3)) + 1.0f)) +
                       mean(col_mean(relu(u)) + col_sum(pow(clamp_st(u, -1.0f, 1.0f), 2.0f))) +
                       mean(row_mean(log(abs2(u) + 1.0f))) + mean(neg(q) / (square(q) + 1.0f));
    Var<float> loss = mean(logp * 0.2f - q) + td + extra * 1e-3f;
    t.backward(loss);
    t.backward(td);  // a second loss of the same graph
  }
  static Var<float> abs2(Var<float> x) { return x * x; }
};

TEST_CASE("the counting hooks see allocations (so the test below can fail)") {
  Counted c = allocations_of([] {
    std::vector<int> v(1000);
    void* p = std::malloc(64);
    std::free(p);
    Matrix<float> m(300, 300);  // Eigen's aligned_malloc
    Tape<float> t;              // and the tape's first arena block
    t.input(m.setZero());
  });
  CHECK(c.news >= 1);
  CHECK(c.mallocs >= 2);
}

TEST_CASE("a graph of the same shape allocates nothing after the first step") {
  Step step;
  step();  // the first step sizes the arena and the node list
  step();
  Counted c = allocations_of([&] {
    for (int i = 0; i < 3; ++i) step();
  });
  CHECK(c.mallocs == 0);
  CHECK(c.news == 0);
}

TEST_CASE("a 256x256x256 float product allocates nothing") {
  // Eigen on one thread (mdpo sets it so); Eigen's own OpenMP path allocates a packing buffer
  // per product.
  Matrix<float> a = Matrix<float>::Random(256, 256), b = Matrix<float>::Random(256, 256),
                c(256, 256);
  c.noalias() = a * b;
  Counted n = allocations_of([&] {
    c.noalias() = a * b;
    c.noalias() += a.transpose() * b;
    c.noalias() += a * b.transpose();
  });
  CHECK(n.mallocs == 0);
  CHECK(n.news == 0);
}

TEST_CASE("Adam steps, Polyak updates and assignments allocate nothing") {
  nn::Rng rng(1);
  nn::MLP<float> net({23, 256, 256, 1}, "q", rng);
  nn::MLP<float> target = net;
  nn::Adam<float> adam(net.parameters());
  nn::ParameterSet<float> src = net.parameters(), dst = target.parameters();
  for (Param<float>* p : src) p->grad.setRandom();
  adam.step();
  Counted c = allocations_of([&] {
    for (int i = 0; i < 3; ++i) {
      adam.step();
      adam.zero_grad();
      dst.polyak_update(src, 0.005f);
      dst.assign(src);
    }
  });
  CHECK(c.mallocs == 0);
  CHECK(c.news == 0);
}

TEST_CASE(
    "a whole SAC or MDPO-Auto gradient step, replay sampling included, allocates nothing, on 1 and "
    "2 threads, in fp32 and (where the CPU has it) bf16") {
  rl::AgentConfig c;
  c.obs_dim = 17;
  c.act_dim = 6;
  rl::ReplayBuffer buffer(1000, 17, 6);
  nn::Rng rng(3);
  std::vector<double> obs(17), next(17);
  std::vector<float> act(6);
  for (int k = 0; k < 1000; ++k) {
    for (double& o : obs) o = rng.normal();
    for (double& o : next) o = rng.normal();
    for (float& a : act) a = static_cast<float>(rng.uniform(-1, 1));
    buffer.add(obs.data(), act.data(), rng.normal(), next.data(), k % 100 == 0, false);
  }
  struct Case {
    bool sac;
    int threads;
    Precision precision;
  };
  const Precision fp32 = Precision::fp32;
  std::vector<Case> cases = {{true, 1, fp32}, {false, 1, fp32}, {true, 2, fp32}, {false, 2, fp32}};
  if (bf16_supported()) {
    for (Case x : std::vector<Case>(cases)) {
      cases.push_back({x.sac, x.threads, Precision::bf16});
      cases.push_back({x.sac, x.threads, Precision::bf16_backward});
    }
  }
  for (auto [sac, threads, precision] : cases) {
    INFO(std::string(sac ? "SAC" : "MDPO-Auto")
         << " on " << threads << " threads, precision " << static_cast<int>(precision));
    set_threads(threads);
    set_precision(precision);
    c.old_policy_interval = 2;  // the pi_k copy is part of the measured steps
    std::unique_ptr<rl::Agent> agent = sac ? rl::make_sac(c, 1) : rl::make_mdpo(c, 1);
    rl::Batch<float> batch;
    Matrix<float> eps(256, 6), eps_next(256, 6);
    auto step = [&] {
      buffer.sample(rng, 256, false, batch);
      rng.fill_normal(eps);
      rng.fill_normal(eps_next);
      agent->update(batch, eps, eps_next);
    };
    step();
    step();
    Counted n = allocations_of([&] {
      for (int i = 0; i < 3; ++i) step();
    });
    set_threads(1);
    set_precision(Precision::fp32);
    CHECK(n.mallocs == 0);
    CHECK(n.news == 0);
  }
}

}  // namespace
}  // namespace mdpo::ad
