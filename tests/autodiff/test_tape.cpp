// The tape's own behaviour: parameters, accumulation, stop_gradient, reuse across steps.
#include "check.hpp"

namespace mdpo::ad::test {
namespace {

TEST_CASE("backward accumulates into parameter grads, an optimizer zeroes them") {
  Param<double> w("w", 2, 2);
  w.value << 1, 2, 3, 4;
  Tape<double> t;
  V x = t.param(w);
  V loss = sum(square(x));  // d/dw = 2w
  t.backward(loss);
  CHECK(w.grad == 2 * w.value);
  t.backward(loss);  // a second backward of the same loss adds again
  CHECK(w.grad == 4 * w.value);
  w.zero_grad();
  CHECK(w.grad.isZero());
}

TEST_CASE("a parameter used twice gets both contributions") {
  Param<double> w("w", 1, 3);
  w.value << 1, -2, 3;
  Tape<double> t;
  V a = t.param(w), b = t.param(w);
  t.backward(sum(a * b + a));  // d/dw (w^2 + w) = 2w + 1
  CHECK(w.grad == (2 * w.value.array() + 1).matrix());
}

TEST_CASE("stop_gradient cuts the graph, inputs get no adjoint") {
  Param<double> w("w", 1, 2);
  w.value << 3, 5;
  Tape<double> t;
  V x = t.param(w);
  V data = t.input(Mat::Ones(1, 2));
  V loss = sum(x * stop_gradient(x) + data);  // d/dw = stop(w) only
  CHECK_FALSE(stop_gradient(x).needs_grad());
  CHECK_FALSE(data.needs_grad());
  CHECK(data.grad().size() == 0);
  t.backward(loss);
  CHECK(w.grad == w.value);
}

TEST_CASE("a frozen parameter is used without a gradient, gradients still reach the input") {
  Param<double> w("w", 2, 2), x("x", 1, 2);
  w.value << 1, 2, 3, 4;
  x.value << 1, -1;
  Tape<double> t;
  V y = sum(matmul(t.param(x), t.frozen(w)));
  t.backward(y);
  CHECK(w.grad.isZero());
  Mat want(1, 2);
  want << 3, 7;  // row sums of w
  CHECK(x.grad == want);
}

TEST_CASE("a graph with no parameter has nothing to differentiate") {
  Tape<double> t;
  V y = sum(t.input(Mat::Ones(2, 2)));
  CHECK_FALSE(y.needs_grad());
  t.backward(y);  // a no-op, not an error
  CHECK(y.item() == 4);
}

TEST_CASE("two losses of one graph, differentiated in turn") {
  Param<double> w("w", 1, 1), v("v", 1, 1);
  w.value << 2;
  v.value << 3;
  Tape<double> t;
  V h = t.param(w) * t.param(v);  // shared intermediate
  V l1 = square(h), l2 = h * 5.0;
  t.backward(l1);  // 2 h v, 2 h w
  t.backward(l2);  // 5 v, 5 w: the adjoint of h was zeroed in between
  CHECK(w.grad(0) == doctest::Approx(2 * 6 * 3 + 5 * 3));
  CHECK(v.grad(0) == doctest::Approx(2 * 6 * 2 + 5 * 2));
}

TEST_CASE("backward visits only what the loss depends on") {
  Param<double> w("w", 1, 1), v("v", 1, 1);
  w.value << 2;
  v.value << 3;
  Tape<double> t;
  V a = square(t.param(w));  // only in l1
  V b = t.param(v) * 4.0;    // only in l2
  V l1 = sum(a), l2 = sum(b);
  t.backward(l2);
  CHECK(w.grad(0) == 0);
  CHECK(v.grad(0) == 4);
  t.backward(l1);
  CHECK(w.grad(0) == 4);
  CHECK(v.grad(0) == 4);
}

TEST_CASE("reset keeps the memory: the same graph again needs no more") {
  Param<double> w("w", 64, 32), b("b", 1, 32);
  Mat x = random_matrix(128, 64, 1);
  Tape<double> t;
  std::size_t first = 0;
  for (int step = 0; step < 3; ++step) {
    t.reset();
    V y = linear_relu(t.input(x), t.param(w), t.param(b));
    t.backward(mean(square(y)));
    if (step == 0) first = t.arena_bytes();
    CHECK(t.arena_bytes() == first);
    CHECK(t.size() == 6);  // input, w, b, linear_relu, square, mean
  }
}

// Adjoints are not zeroed up front: a product or layer overwrites a fresh one (beta 0), and the
// sweep zeroes a fresh input of any other op just before it adds. So the memory an adjoint
// reuses must never show: after a graph that left large adjoints in the arena, the same graph
// gives the same gradients bit for bit, and they match finite differences.
TEST_CASE("fresh adjoints over reused memory: overwritten or zeroed, never added to") {
  std::vector<Param<double>> ps;
  for (auto [r, c] : {std::pair{4, 5},
                      {1, 5},
                      {5, 3},
                      {1, 3},
                      {5, 3},
                      {3, 2},
                      {1, 2},
                      {3, 2},
                      {1, 2},
                      {5, 3},
                      {1, 3}}) {
    ps.emplace_back("p", r, c);
    ps.back().value = random_matrix(r, c, ps.size());
  }
  Param<double> frozen_w("wf", 5, 3), frozen_b("bf", 1, 3);
  frozen_w.value = random_matrix(5, 3, 50);
  frozen_b.value = random_matrix(1, 3, 51);
  Mat x_in = random_matrix(5, 4, 60), x2_in = random_matrix(5, 5, 61);
  V pair_out;  // linear_pair's output below, for its adjoint
  auto graph = [&](Tape<double>& t, double scale) {
    auto p = [&](int i) { return t.param(ps[static_cast<std::size_t>(i)]); };
    V h = linear_relu(t.input(x_in * scale), p(0), p(1));  // 5 x 5, four consumers:
    V a = sum(linear(h, p(2), p(3)));                      // a layer (assigns)
    V m = mean(square(matmul(h, h)));                      // both inputs of one product
    V e = sum(exp(h * 0.1));                               // an elementwise op (zeroed)
    V w = square(p(4));                                    // a weight that is a node
    V l = sum(linear(h, w, p(10)));
    // A pair beside a frozen network (pi beside pi_k): only group 0 carries a gradient, so
    // the next pair, reading it group by group, writes half of its adjoint; the rest is zeroed.
    // (The graph that leaves garbage trains group 1 too, so that it writes that half.)
    V wf = scale == 1.0 ? t.frozen(frozen_w) : t.param(frozen_w);
    pair_out = linear_pair(t.input(x2_in), p(9), p(10), wf, t.frozen(frozen_b), true);
    V q = sum(linear_pair(pair_out, p(5), p(6), p(7), p(8), false));
    return (a + m + e + l + q) * scale;
  };
  GradCheckOptions options;
  options.tolerance = kTolerance;
  std::vector<Param<double>*> params;
  for (Param<double>& q : ps) params.push_back(&q);
  const GradCheckResult r = check_gradients(
      "fresh adjoints", [&](Tape<double>& t) { return graph(t, 1.0); }, params, options);
  INFO(r.report());
  CHECK(r.passed);

  Tape<double> t;
  std::vector<Mat> first;
  for (double scale : {1.0, 1e3, 1.0}) {  // the middle graph leaves large adjoints behind
    t.reset();
    for (Param<double>& q : ps) q.zero_grad();
    t.backward(graph(t, scale));
    if (scale != 1.0) continue;
    CHECK(pair_out.grad().rightCols(3).isZero());  // group 1's half: no gradient
    if (first.empty()) {
      for (Param<double>& q : ps) first.push_back(q.grad);
    } else {
      for (std::size_t i = 0; i < ps.size(); ++i) CHECK(ps[i].grad == first[i]);
    }
  }
}

TEST_CASE("backward: the loss must be 1x1 unless a seed is given") {
  Param<double> w("w", 2, 3);
  Tape<double> t;
  V y = t.param(w) * 2.0;
  CHECK_THROWS_WITH_AS(t.backward(y),
                       "backward: the loss must be 1x1, got 2x3 (pass a seed for a "
                       "vector-Jacobian product)",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(t.backward(y, Mat::Ones(3, 2)),
                       "backward: seed is 3x2 but the output is 2x3", std::invalid_argument);
  t.backward(y, Mat::Ones(2, 3));
  CHECK(w.grad == Mat::Constant(2, 3, 2.0));
  CHECK_THROWS_WITH_AS(y.item(), "item: expected a 1x1 value, got 2x3", std::invalid_argument);
}

TEST_CASE("a parameter whose grad does not match its value is refused") {
  Param<double> w("w", 2, 3);
  w.grad.resize(3, 2);
  Tape<double> t;
  CHECK_THROWS_WITH_AS(t.param(w), "param 'w': grad is 3x2 but value is 2x3",
                       std::invalid_argument);
}

}  // namespace
}  // namespace mdpo::ad::test
