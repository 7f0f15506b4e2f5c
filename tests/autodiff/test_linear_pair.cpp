// linear_pair: finite-difference gradients (shared and split input, ReLU or not, frozen
// weights), equality with two linear ops, a trained network beside a frozen one, and the same
// bits on 1 and 2 threads.
#include "autodiff/threads.hpp"
#include "check.hpp"

namespace mdpo::ad::test {
namespace {

// x, W0, b0, W1, b1 with every pre-activation at least `margin` from 0 (relu's kink).
std::vector<Mat> pair_inputs(Index batch, Index x_cols, Index in, Index out, std::uint64_t seed,
                             double margin) {
  for (;; seed += 101) {
    std::vector<Mat> v = {random_matrix(batch, x_cols, seed), random_matrix(in, out, seed + 1),
                          random_matrix(1, out, seed + 2), random_matrix(in, out, seed + 3),
                          random_matrix(1, out, seed + 4)};
    double closest = 1e9;
    for (int g = 0; g < 2; ++g) {
      Mat xg = x_cols == in ? v[0] : Mat(v[0].middleCols(g * in, in));
      Mat pre = (xg * v[1 + 2 * g]).rowwise() + v[2 + 2 * g].row(0);
      closest = std::min(closest, pre.cwiseAbs().minCoeff());
    }
    if (closest > margin) return v;
  }
}

V pair_of(const Vs& v, bool relu) { return linear_pair(v[0], v[1], v[2], v[3], v[4], relu); }

TEST_CASE("linear_pair: gradients, shared and split input") {
  auto plain = [](Tape<double>&, const Vs& v) { return pair_of(v, false); };
  auto relu = [](Tape<double>&, const Vs& v) { return pair_of(v, true); };
  expect_gradients("linear_pair shared 5x3 -> 2+2", plain, pair_inputs(5, 3, 3, 2, 1, 0.0));
  expect_gradients("linear_pair split 5x(4+4) -> 3+3", plain, pair_inputs(5, 8, 4, 3, 2, 0.0));
  expect_gradients("linear_pair relu shared 6x4 -> 3+3", relu, pair_inputs(6, 4, 4, 3, 3, 1e-3));
  expect_gradients("linear_pair relu split 6x(3+3) -> 2+2", relu, pair_inputs(6, 6, 3, 2, 4, 1e-3));
}

TEST_CASE("linear_pair: equals two linear ops, and so do its gradients") {
  for (bool shared : {true, false}) {
    std::vector<Mat> in = pair_inputs(7, shared ? 5 : 10, 5, 4, 5, 1e-3);
    Tape<double> t;
    V x = t.input(in[0]);
    Param<double> w0("w0", 5, 4), b0("b0", 1, 4), w1("w1", 5, 4), b1("b1", 1, 4);
    w0.value = in[1], b0.value = in[2], w1.value = in[3], b1.value = in[4];
    V y = linear_pair(x, t.param(w0), t.param(b0), t.param(w1), t.param(b1), true);
    Mat x0 = shared ? in[0] : Mat(in[0].leftCols(5)), x1 = shared ? in[0] : Mat(in[0].rightCols(5));
    Mat y0 = ((x0 * in[1]).rowwise() + in[2].row(0)).cwiseMax(0.0);
    Mat y1 = ((x1 * in[3]).rowwise() + in[4].row(0)).cwiseMax(0.0);
    CHECK((y.value().leftCols(4) - y0).cwiseAbs().maxCoeff() < 1e-14);
    CHECK((y.value().rightCols(4) - y1).cwiseAbs().maxCoeff() < 1e-14);
    // The gradient of sum(y[:, 4:]) reaches W1 and b1 only.
    Mat seed = Mat::Zero(7, 8);
    seed.rightCols(4).setOnes();
    t.backward(y, seed);
    CHECK(w0.grad.isZero());
    CHECK(b0.grad.isZero());
    Mat mask = (y1.array() > 0).cast<double>();
    CHECK((w1.grad - x1.transpose() * mask).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("linear_pair: frozen weights pass gradients to the input only") {
  auto frozen = [](Tape<double>& t, const Vs& v) {
    static std::vector<Mat> w = pair_inputs(4, 6, 6, 3, 6, 1e-3);
    static Param<double> w0("w0", 6, 3), b0("b0", 1, 3), w1("w1", 6, 3), b1("b1", 1, 3);
    w0.value = w[1], b0.value = w[2], w1.value = w[3], b1.value = w[4];
    return linear_pair(v[0], t.frozen(w0), t.frozen(b0), t.frozen(w1), t.frozen(b1), true);
  };
  expect_gradients("linear_pair frozen shared", frozen, {pair_inputs(4, 6, 6, 3, 6, 1e-3)[0]});
}

// A trained network beside a frozen one, two layers deep (pi beside pi_k, V beside V_target):
// the second layer writes only the trained half of its input's adjoint. Run over arena memory
// that a fully trained graph left large values in, the frozen half must come out exactly zero
// and the trained half must be the trained network's own gradient.
TEST_CASE("linear_pair: beside a frozen network, the input's adjoint is zero in its half") {
  const Index batch = 5, in = 3, hidden = 4, out = 2;
  Mat x = random_matrix(batch, in, 12);
  std::vector<Param<double>> p;
  for (auto [rows, cols] : {std::pair<Index, Index>{in, hidden},
                            {1, hidden},
                            {in, hidden},
                            {1, hidden},
                            {hidden, out},
                            {1, out},
                            {hidden, out},
                            {1, out}}) {
    p.emplace_back(std::to_string(p.size()), rows, cols);
    p.back().value = random_matrix(rows, cols, 20 + p.size());
  }
  Tape<double> t;
  auto layers = [&](bool frozen_half) {
    auto w = [&](std::size_t i) {
      return frozen_half && i % 4 >= 2 ? t.frozen(p[i]) : t.param(p[i]);
    };
    V h = linear_pair(t.input(x), w(0), w(1), w(2), w(3), true);
    V y = linear_pair(h, w(4), w(5), w(6), w(7), true);
    t.backward(y, Mat::Constant(batch, 2 * out, frozen_half ? 1.0 : 1e6));
    return h;
  };
  layers(false);  // every adjoint large
  t.reset();
  V h = layers(true);
  CHECK(h.grad().rightCols(hidden).isZero(0.0));
  // The trained half by hand: dh = (dy masked by y > 0) W4^T.
  Mat h0 = ((x * p[0].value).rowwise() + p[1].value.row(0)).cwiseMax(0.0);
  Mat y0 = (h0 * p[4].value).rowwise() + p[5].value.row(0);
  Mat dh0 = (y0.array() > 0).cast<double>().matrix() * p[4].value.transpose();
  CHECK((h.grad().leftCols(hidden) - dh0).cwiseAbs().maxCoeff() < 1e-12);
  // The trained network's parameters through both layers, against central differences, with
  // every pre-activation away from the ReLU's kink.
  Mat pre1 = (x * p[0].value).rowwise() + p[1].value.row(0);
  REQUIRE(std::min(pre1.cwiseAbs().minCoeff(), y0.cwiseAbs().minCoeff()) > 1e-3);
  auto trained = [&](Tape<double>& tt, const Vs& v) {
    V h1 = linear_pair(tt.input(x), v[0], v[1], tt.frozen(p[2]), tt.frozen(p[3]), true);
    return linear_pair(h1, v[2], v[3], tt.frozen(p[6]), tt.frozen(p[7]), true);
  };
  expect_gradients("linear_pair beside a frozen network, two layers", trained,
                   {p[0].value, p[1].value, p[4].value, p[5].value});
}

TEST_CASE("linear_pair: 2 threads give the same bits as 1") {
  using F = Matrix<float>;
  auto run = [](int threads) {
    set_threads(threads);
    Tape<float> t;
    F x = F::Random(256, 23);
    Param<float> w0("w0", 23, 256), b0("b0", 1, 256), w1("w1", 23, 256), b1("b1", 1, 256);
    for (Param<float>* p : {&w0, &b0, &w1, &b1})
      p->value = F::Random(p->value.rows(), p->value.cols());
    Var<float> xv = t.input(x);
    Var<float> y = linear_pair(xv, t.param(w0), t.param(b0), t.param(w1), t.param(b1), true);
    t.backward(mean(square(y)));
    set_threads(1);
    return std::vector<F>{y.value(), w0.grad, b1.grad};
  };
  std::srand(3);
  std::vector<F> one = run(1);
  std::srand(3);
  std::vector<F> two = run(2);
  for (std::size_t i = 0; i < one.size(); ++i) CHECK(one[i] == two[i]);
}

TEST_CASE("linear_pair: shape errors") {
  Tape<double> t;
  V x = t.input(Mat::Zero(3, 4));
  V w = t.input(Mat::Zero(4, 2)), b = t.input(Mat::Zero(1, 2)), w3 = t.input(Mat::Zero(3, 2));
  CHECK_THROWS_WITH_AS(linear_pair(x, w, b, w3, b, false),
                       "linear_pair: W0, b0, W1, b1 have shapes 4x2, 1x2, 3x2, 1x2 (need equal W, "
                       "b 1 x W.cols)",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(linear_pair(t.input(Mat::Zero(3, 5)), w, b, w, b, false),
                       "linear_pair: x has shape 3x5 but W is 4x2 (x.cols must be W.rows or 2 "
                       "W.rows)",
                       std::invalid_argument);
}

}  // namespace
}  // namespace mdpo::ad::test
