// The checker itself: it must catch a wrong backward, and it checks a whole network.
#include "check.hpp"

namespace mdpo::ad::test {
namespace {

// x^2 with a deliberately wrong derivative (x instead of 2x).
V bad_square(V x) {
  static constexpr OpTag kBadSquare{"bad_square"};
  V y = x.tape().record(kBadSquare, x.rows(), x.cols(), {x},
                        [](Tape<double>& t, const Node<double>& n) {
                          Node<double>& x = t.node(n.in[0]);
                          x.adj.array() += n.adj.array() * x.value.array();
                        });
  y.tape().node(y.id()).value = x.value().array().square().matrix();
  return y;
}

TEST_CASE("the checker catches a wrong backward, full Jacobian and scalarized") {
  for (auto [rows, cols] : {std::pair<Index, Index>{3, 2}, {20, 10}}) {
    const Mat x = random_matrix(rows, cols, 3, 0.5, 1.5);
    GradCheckResult r = check_gradients(
        "bad_square", [](Tape<double>&, const Vs& v) { return bad_square(v[0]); }, {x});
    INFO(r.report());
    CHECK_FALSE(r.passed);
    CHECK(r.error == doctest::Approx(0.5).epsilon(1e-4));  // |x - 2x| / |2x|
    CHECK(r.analytic == doctest::Approx(r.numeric / 2).epsilon(1e-4));
    CHECK(r.report().find("FAILED") != std::string::npos);
  }
}

TEST_CASE("the checker reports a NaN gradient as a failure") {
  GradCheckResult r = check_gradients(
      "sqrt at 0", [](Tape<double>&, const Vs& v) { return sqrt(v[0] - v[0]); }, {Mat::Ones(1, 1)});
  CHECK_FALSE(r.passed);
}

TEST_CASE("composite: a 2-layer MLP with a mean-squared loss, every gradient checked") {
  const Mat target = random_matrix(6, 2, 9);
  // inputs: x, W1, b1, W2, b2
  std::vector<Mat> in = {random_matrix(6, 4, 1), random_matrix(4, 8, 2), random_matrix(1, 8, 3),
                         random_matrix(8, 2, 4), random_matrix(1, 2, 5)};
  Mat pre = (in[0] * in[1]).rowwise() + in[2].row(0);
  REQUIRE(pre.cwiseAbs().minCoeff() > 1e-3);  // away from the ReLU kink
  GradCheckResult r = expect_gradients(
      "mlp mse",
      [target](Tape<double>& t, const Vs& v) {
        V h = linear_relu(v[0], v[1], v[2]);
        V y = linear(h, v[3], v[4]);
        return mean(square(y - t.input(target)));
      },
      in);
  CHECK(r.checked == 6 * 4 + 4 * 8 + 8 + 8 * 2 + 2);
}

TEST_CASE("random_matrix is reproducible, away_from keeps a margin") {
  CHECK(random_matrix(3, 3, 42) == random_matrix(3, 3, 42));
  CHECK(random_matrix(3, 3, 42) != random_matrix(3, 3, 43));
  Mat x = away_from(random_matrix(50, 50, 1), {0.0, 0.5}, 0.05);
  CHECK(x.cwiseAbs().minCoeff() >= 0.05);
  CHECK((x.array() - 0.5).abs().minCoeff() >= 0.05 - 1e-12);
}

}  // namespace
}  // namespace mdpo::ad::test
