// Finite-difference checks of matmul and the fused layers, the shape ops, the reductions and
// the tanh-Gaussian log-density; their exact values and shape errors.
#include <cmath>

#include "check.hpp"

namespace mdpo::ad::test {
namespace {

// x, W, b with every pre-activation x W + b at least `margin` from 0 (relu's kink).
std::vector<Mat> layer_inputs(Index batch, Index in, Index out, std::uint64_t seed, double margin) {
  for (;; seed += 101) {
    Mat x = random_matrix(batch, in, seed), w = random_matrix(in, out, seed + 1);
    Mat b = random_matrix(1, out, seed + 2);
    Mat pre = (x * w).rowwise() + b.row(0);
    if (pre.cwiseAbs().minCoeff() > margin) return {x, w, b};
  }
}

TEST_CASE("matmul: gradients") {
  expect_gradients("matmul 4x3 3x2", [](Tape<double>&, const Vs& v) { return matmul(v[0], v[1]); },
                   {random_matrix(4, 3, 1), random_matrix(3, 2, 2)});
  expect_gradients("matmul 8x16 16x12",
                   [](Tape<double>&, const Vs& v) { return matmul(v[0], v[1]); },
                   {random_matrix(8, 16, 3), random_matrix(16, 12, 4)});
  expect_gradients("matmul 5x7 7x1 (vector)",
                   [](Tape<double>&, const Vs& v) { return matmul(v[0], v[1]); },
                   {random_matrix(5, 7, 5), random_matrix(7, 1, 6)});
}

TEST_CASE("linear, linear_relu: gradients") {
  auto lin = [](Tape<double>&, const Vs& v) { return linear(v[0], v[1], v[2]); };
  auto lin_relu = [](Tape<double>&, const Vs& v) { return linear_relu(v[0], v[1], v[2]); };
  expect_gradients("linear 4x3 -> 2", lin, layer_inputs(4, 3, 2, 10, 0.0));
  expect_gradients("linear 8x16 -> 12", lin, layer_inputs(8, 16, 12, 11, 0.0));
  expect_gradients("linear_relu 4x3 -> 2", lin_relu, layer_inputs(4, 3, 2, 12, 1e-3));
  expect_gradients("linear_relu 8x16 -> 12", lin_relu, layer_inputs(8, 16, 12, 13, 1e-3));
}

TEST_CASE("linear: exact values, linear_relu = relu(linear)") {
  Tape<double> t;
  Mat x(2, 2), w(2, 3), b(1, 3), want(2, 3);
  x << 1, 2, 3, 4;
  w << 1, 0, -1, 0, 1, 1;
  b << 0.5, -10, 0;
  want << 1.5, -8, 1, 3.5, -6, 1;
  V y = linear(t.input(x), t.input(w), t.input(b));
  CHECK(y.value() == want);
  CHECK(linear_relu(t.input(x), t.input(w), t.input(b)).value() == want.cwiseMax(0.0));
  CHECK(matmul(t.input(x), t.input(w)).value() == x * w);
}

TEST_CASE("concat_cols, slice_cols: gradients and values") {
  expect_gradients("concat_cols",
                   [](Tape<double>&, const Vs& v) { return concat_cols(v[0], v[1]); },
                   {random_matrix(4, 3, 20), random_matrix(4, 2, 21)});
  expect_gradients("slice_cols", [](Tape<double>&, const Vs& v) { return slice_cols(v[0], 1, 3); },
                   {random_matrix(4, 5, 22)});
  Tape<double> t;
  Mat a = random_matrix(3, 2, 23), b = random_matrix(3, 4, 24);
  V c = concat_cols(t.input(a), t.input(b));
  CHECK(c.value().leftCols(2) == a);
  CHECK(c.value().rightCols(4) == b);
  CHECK(slice_cols(c, 2, 4).value() == b);
}

TEST_CASE("reductions: gradients at a full-Jacobian shape and a scalarized one") {
  using Fn = V (*)(V);
  const std::pair<const char*, Fn> ops[] = {
      {"sum", [](V x) { return sum(x); }},         {"mean", [](V x) { return mean(x); }},
      {"col_sum", [](V x) { return col_sum(x); }}, {"col_mean", [](V x) { return col_mean(x); }},
      {"row_sum", [](V x) { return row_sum(x); }}, {"row_mean", [](V x) { return row_mean(x); }},
  };
  for (auto [name, op] : ops) {
    for (auto [rows, cols] : {std::pair<Index, Index>{4, 3}, {30, 20}}) {
      expect_gradients(std::string(name) + " " + shape_str(rows, cols),
                       [op = op](Tape<double>&, const Vs& v) { return op(v[0]); },
                       {random_matrix(rows, cols, 30)});
    }
  }
}

TEST_CASE("reductions: exact values and shapes") {
  Tape<double> t;
  Mat x(2, 3);
  x << 1, 2, 3, 4, 5, 6;
  V v = t.input(x);
  CHECK(sum(v).item() == 21);
  CHECK(mean(v).item() == 3.5);
  Mat cs(1, 3), rs(2, 1);
  cs << 5, 7, 9;
  rs << 6, 15;
  CHECK(col_sum(v).value() == cs);
  CHECK(col_mean(v).value() == cs / 2);
  CHECK(row_sum(v).value() == rs);
  CHECK(row_mean(v).value() == rs / 3);
}

TEST_CASE("tanh_gaussian_log_prob: squash_eps bounds the squash term by -log eps") {
  Tape<double> t;
  Mat u(1, 4);
  u << 0.0, 3.0, -9.0, 30.0;
  const Mat zero = Mat::Zero(1, 4);
  const Mat exact = tanh_gaussian_log_prob(t.input(u), t.input(zero), t.input(zero)).value();
  const Mat eps = tanh_gaussian_log_prob(t.input(u), t.input(zero), t.input(zero), 1e-6).value();
  for (Index j = 0; j < 4; ++j) {
    const double gauss = -0.5 * u(j) * u(j) - 0.5 * std::log(2 * M_PI);
    const double sech2 = 1 / std::cosh(u(j)) / std::cosh(u(j));
    CHECK(exact(j) == doctest::Approx(gauss - std::log(sech2)).epsilon(1e-12));
    CHECK(eps(j) == doctest::Approx(gauss - std::log(sech2 + 1e-6)).epsilon(1e-12));
    CHECK(eps(j) - gauss <= -std::log(1e-6) + 1e-12);
  }
  CHECK(exact(3) - eps(3) > 40);  // 2|u| - 1.39 against 13.8
  CHECK_THROWS_AS(tanh_gaussian_log_prob(t.input(u), t.input(zero), t.input(zero), -1.0),
                  std::invalid_argument);
}

TEST_CASE("tanh_gaussian_log_prob: gradients in u, mu and log_std") {
  auto f = [](Tape<double>&, const Vs& v) { return tanh_gaussian_log_prob(v[0], v[1], v[2]); };
  expect_gradients(
      "tanh_gaussian_log_prob 4x3", f,
      {random_matrix(4, 3, 40, -3, 3), random_matrix(4, 3, 41), random_matrix(4, 3, 42, -2, 1)});
  expect_gradients(
      "tanh_gaussian_log_prob 16x6 (|u| up to 8)", f,
      {random_matrix(16, 6, 43, -8, 8), random_matrix(16, 6, 44), random_matrix(16, 6, 45, -2, 1)});
  // The squash term log(1 - tanh(u)^2 + 1e-6), through saturation (|u| up to 12).
  expect_gradients(
      "tanh_gaussian_log_prob, squash_eps 1e-6",
      [](Tape<double>&, const Vs& v) { return tanh_gaussian_log_prob(v[0], v[1], v[2], 1e-6); },
      {random_matrix(16, 6, 49, -12, 12), random_matrix(16, 6, 50),
       random_matrix(16, 6, 51, -2, 1)});
  // The reparameterized form: u = mu + exp(log_std) eps with eps fixed, summed over dims.
  const Mat eps = random_matrix(5, 3, 46, -2, 2);
  expect_gradients("reparameterized log pi",
                   [eps](Tape<double>& t, const Vs& v) {
                     V u = v[0] + exp(v[1]) * t.input(eps);
                     return row_sum(tanh_gaussian_log_prob(u, v[0], v[1]));
                   },
                   {random_matrix(5, 3, 47), random_matrix(5, 3, 48, -1.5, 0.5)});
}

TEST_CASE("tanh_gaussian_log_prob: matches the direct formula, finite at |u| = 50") {
  Tape<double> t;
  Mat u(1, 5), mu(1, 5), s(1, 5);
  u << -0.7, 0.0, 1.3, 50, -50;
  mu << 0.1, -0.2, 0.4, 49, -49.5;
  s << -0.5, 0.0, 0.3, 2, -20;
  Mat l = tanh_gaussian_log_prob(t.input(u), t.input(mu), t.input(s)).value();
  for (Index i = 0; i < 3; ++i) {
    const double sigma = std::exp(s(i)), z = (u(i) - mu(i)) / sigma;
    const double gauss = -0.5 * z * z - s(i) - 0.5 * std::log(2 * M_PI);
    const double th = std::tanh(u(i));
    CHECK(l(i) == doctest::Approx(gauss - std::log(1 - th * th)).epsilon(1e-12));
  }
  CHECK(l.allFinite());
  // log(1 - tanh(u)^2) -> 2 log 2 - 2|u| for large |u|.
  const double z3 = (u(3) - mu(3)) / std::exp(s(3));
  CHECK(l(3) == doctest::Approx(-0.5 * z3 * z3 - s(3) - 0.5 * std::log(2 * M_PI) -
                                (2 * std::log(2.0) - 100)));
}

TEST_CASE("matmul, linear, shape ops, dist: shape errors name the op and the shapes") {
  Tape<double> t;
  V a = t.input(Mat::Zero(3, 4)), b = t.input(Mat::Zero(5, 2)), w = t.input(Mat::Zero(4, 2));
  CHECK_THROWS_WITH_AS(matmul(a, b), "matmul: shapes 3x4 and 5x2 do not fit (a.cols != b.rows)",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(linear(a, b, t.input(Mat::Zero(1, 2))),
                       "linear: x and W have shapes 3x4 and 5x2 (x.cols != W.rows)",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(linear_relu(a, w, t.input(Mat::Zero(2, 1))),
                       "linear_relu: W and b have shapes 4x2 and 2x1 (b must be 1 x W.cols)",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(concat_cols(a, b), "concat_cols: shapes 3x4 and 5x2: rows differ",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(slice_cols(a, 2, 3), "slice_cols: columns [2, 5) outside shape 3x4",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(tanh_gaussian_log_prob(a, a, w),
                       "tanh_gaussian_log_prob: shapes 3x4 and 4x2 differ", std::invalid_argument);
}

}  // namespace
}  // namespace mdpo::ad::test
