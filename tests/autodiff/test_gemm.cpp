// ad::product on libxsmm's kernels (gemm.hpp) against Eigen's product in double: every
// orientation the engine uses, column blocks of larger matrices, accumulation, and 1 vs 2
// threads bit for bit.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "autodiff/autodiff.hpp"
#include "autodiff/threads.hpp"

namespace mdpo::ad {
namespace {

using MatF = Matrix<float>;
using MatD = Matrix<double>;

struct Case {
  Index m, k, n;
  bool ta, tb, add;
};

// The largest error relative to the largest entry of the exact (double) product.
double rel_error(const MatF& got, const MatD& want) {
  return (got.cast<double>() - want).cwiseAbs().maxCoeff() / want.cwiseAbs().maxCoeff();
}

// A case's random operands, stored as the engine would pass them, and their double op(A), op(B).
struct Operands {
  MatF a, b, c0;
  MatD ad, bd;
  explicit Operands(const Case& c)
      : a(c.ta ? MatF::Random(c.k, c.m) : MatF::Random(c.m, c.k)),
        b(c.tb ? MatF::Random(c.n, c.k) : MatF::Random(c.k, c.n)),
        c0(MatF::Random(c.m, c.n)),
        ad(c.ta ? MatD(a.cast<double>().transpose()) : MatD(a.cast<double>())),
        bd(c.tb ? MatD(b.cast<double>().transpose()) : MatD(b.cast<double>())) {}
  // What the product adds onto: C0 if the case accumulates, else zero (double).
  MatD base(const Case& c) const {
    return c.add ? MatD(c0.cast<double>()) : MatD(MatD::Zero(c.m, c.n));
  }
};

MatF run(const Case& c, const MatF& a, const MatF& b, const MatF& c0) {
  MatF out = c0;
  if (c.ta && c.tb) {
    product(out, a.transpose(), b.transpose(), c.add);
  } else if (c.ta) {
    product(out, a.transpose(), b, c.add);
  } else if (c.tb) {
    product(out, a, b.transpose(), c.add);
  } else {
    product(out, a, b, c.add);
  }
  return out;
}

TEST_CASE("product: libxsmm's kernels agree with Eigen's in every orientation the engine uses") {
  const std::vector<Case> cases = {
      {256, 17, 256, false, false, false},
      {256, 256, 256, false, false, true},
      {17, 256, 256, true, false, true},
      {256, 256, 256, true, false, false},
      {256, 256, 23, false, true, true},
      {256, 256, 256, false, true, false},
      {256, 256, 6, false, false, false},
      {256, 6, 256, false, true, true},
      {256, 256, 1, false, false, false},
      {256, 256, 6, true, false, true},
      {7, 5, 3, false, false, true},
      {64, 33, 96, true, true, false},
      // Above 256 rows or inner size, tiles (gemm.cpp): two, a remainder, four; both at once.
      {64, 512, 48, false, false, false},
      {40, 300, 64, true, false, true},
      {48, 1024, 40, false, true, true},
      {300, 40, 64, false, false, true},
      {520, 300, 20, true, false, false},
      {600, 512, 17, false, true, true}};
  for (const Case& c : cases) {
    INFO(c.m, "x", c.k, "x", c.n, c.ta ? " At" : "", c.tb ? " Bt" : "", c.add ? " +=" : "");
    const Operands o(c);
    const MatF &a = o.a, &b = o.b, &c0 = o.c0;
    const MatD want = o.base(c) + o.ad * o.bd;
    set_threads(1);
    set_fast_gemm(true);
    const MatF fast = run(c, a, b, c0);
    set_fast_gemm(false);
    const MatF eigen = run(c, a, b, c0);
    set_fast_gemm(true);
    // Float sums of k terms of size ~1: a few ulps times sqrt(k) at worst, far below 1e-5.
    CHECK(rel_error(fast, want) < 1e-5);
    CHECK(rel_error(eigen, want) < 1e-5);
    set_threads(2);
    const MatF two = run(c, a, b, c0);
    set_threads(1);
    CHECK((two.array() == fast.array()).all());  // the column split changes no bit
  }
}

TEST_CASE("product: a column block of a larger matrix, as linear_pair passes them") {
  const MatF a = MatF::Random(256, 40), b = MatF::Random(40, 300);
  MatF out = MatF::Zero(256, 300), want = MatF::Zero(256, 300);
  set_fast_gemm(true);
  product(out.middleCols(20, 256), a, b.middleCols(30, 256), false);
  set_fast_gemm(false);
  product(want.middleCols(20, 256), a, b.middleCols(30, 256), false);
  set_fast_gemm(true);
  CHECK((out.leftCols(20).array() == 0).all());
  CHECK((out.rightCols(24).array() == 0).all());
  CHECK(rel_error(out, want.cast<double>()) < 1e-5);
}

TEST_CASE("product: libxsmm is in use when it was built in") {
#ifdef MDPO_TEST_EXPECT_LIBXSMM
  const MatF a = MatF::Random(64, 64), b = MatF::Random(64, 64);
  MatF c(64, 64);
  CHECK(
      detail::fast_gemm(c.data(), 64, a.data(), 64, false, b.data(), 64, false, 64, 64, 64, false));
  CHECK((c - a * b).cwiseAbs().maxCoeff() < 1e-4f);
#else
  CHECK_FALSE(fast_gemm());
#endif
}

// x rounded to bfloat16 (nearest even), as the bf16 products round their inputs.
double to_bf16(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  u = ((u + 0x7fffu + ((u >> 16) & 1u)) >> 16) << 16;
  float r;
  std::memcpy(&r, &u, sizeof r);
  return r;
}

TEST_CASE("product in bf16: inputs rounded to bfloat16, accumulated in float") {
  std::string why;
  if (!bf16_supported(&why)) {
    CHECK_THROWS_WITH(set_precision(Precision::bf16), why.c_str());
    CHECK(precision() == Precision::fp32);
    MESSAGE("bf16 not checked here: " << why);
    return;
  }
  // Odd k (23, 17) takes the zero-padded path; transposes, accumulation and a column split too;
  // the last four have fewer than 16 columns or inner size, and stay fp32.
  const std::vector<Case> cases = {
      {256, 23, 256, false, false, false},
      {256, 256, 256, false, false, true},
      {17, 256, 256, true, false, true},
      {256, 256, 23, false, true, true},
      {64, 33, 96, true, true, false},
      {256, 17, 300, false, false, true},
      {256, 256, 1, false, false, false},
      {256, 256, 6, true, false, true},
      {256, 6, 256, false, true, false},
      {7, 5, 3, false, false, true},
      // Larger than the engine's tiles (256): rows, an odd inner size, both; on 2 threads too.
      {300, 520, 40, false, false, true},
      {520, 301, 64, true, false, false},
      {64, 1024, 48, false, true, true}};
  for (const Case& c : cases) {
    INFO(c.m, "x", c.k, "x", c.n, c.ta ? " At" : "", c.tb ? " Bt" : "", c.add ? " +=" : "");
    const Operands o(c);
    const MatF &a = o.a, &b = o.b, &c0 = o.c0;
    const MatD &ad = o.ad, &bd = o.bd, base = o.base(c);
    const MatD exact = base + ad * bd;
    const MatD rounded = base + ad.unaryExpr([](double x) { return to_bf16(float(x)); }) *
                                    bd.unaryExpr([](double x) { return to_bf16(float(x)); });
    set_threads(1);
    set_precision(Precision::bf16);
    const MatF got = run(c, a, b, c0);
    set_threads(2);
    const MatF two = run(c, a, b, c0);
    set_threads(1);
    set_precision(Precision::fp32);
    CHECK((two.array() == got.array()).all());
    if (c.k < 16 || c.n < 16) {  // an output layer's shape: stays fp32 (gemm.hpp)
      CHECK(rel_error(got, exact) < 1e-5);
      continue;
    }
    // The product of the rounded inputs, to float accumulation accuracy: the bf16 path ran.
    CHECK(rel_error(got, rounded) < 1e-5);
    // Against the exact product: each term a b within 2^-8 relative (two roundings of 2^-9).
    const MatD bound = std::ldexp(1.0, -8) * (ad.cwiseAbs() * bd.cwiseAbs()).array() + 1e-5;
    CHECK(((got.cast<double>() - exact).cwiseAbs().array() <= bound.array()).all());
  }
}

// One layer y = relu(x W + b) with loss sum(y .* r), in the given precision: the forward value,
// W's gradient (x^T g, a backward product) and x's (g W^T, another).
struct Layer {
  MatF y, dw, dx;
};
Layer layer_step(Precision p) {
  std::srand(7);  // the same operands in every call
  const MatF x = MatF::Random(256, 23), r = MatF::Random(256, 256);
  Param<float> w("w", 23, 256), b("b", 1, 256), xp("x", 256, 23);
  w.value = MatF::Random(23, 256), b.value = MatF::Random(1, 256), xp.value = x;
  set_precision(p);
  Tape<float> t;
  Var<float> y = linear_relu(t.param(xp), t.param(w), t.param(b));
  const MatF y_value = y.value();
  t.backward(sum(y * t.input(r)));
  Layer out{y_value, w.grad, xp.grad};
  // After the sweep a forward product is the plain precision's again.
  Tape<float> t2;
  const MatF again = linear_relu(t2.input(x), t2.param(w), t2.param(b)).value();
  set_precision(Precision::fp32);
  CHECK((again.array() == y_value.array()).all());
  return out;
}

TEST_CASE("bf16-backward: the forward products are fp32's, the backward's are bf16's") {
  std::string why;
  if (!bf16_supported(&why)) {
    CHECK_THROWS_WITH(set_precision(Precision::bf16_backward), why.c_str());
    CHECK(precision() == Precision::fp32);
    MESSAGE("bf16-backward not checked here: " << why);
    return;
  }
  const Layer f = layer_step(Precision::fp32), h = layer_step(Precision::bf16),
              mixed = layer_step(Precision::bf16_backward);
  CHECK((mixed.y.array() == f.y.array()).all());  // the forward: fp32, bit for bit
  CHECK((mixed.y.array() != h.y.array()).any());  // (which bf16 is not)
  // The gradients: bf16 products of the same fp32 operands (the forward's values were fp32's
  // here, so each product's inputs are the fp32 run's, rounded), and not fp32's own.
  CHECK((mixed.dw.array() != f.dw.array()).any());
  CHECK((mixed.dx.array() != f.dx.array()).any());
  CHECK(rel_error(mixed.dw, f.dw.cast<double>()) < 1e-2);
  CHECK(rel_error(mixed.dx, f.dx.cast<double>()) < 1e-2);
}

}  // namespace
}  // namespace mdpo::ad
