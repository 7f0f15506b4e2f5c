// The tanh-squashed Gaussian log-density, per action dimension.
#include <cmath>
#include <stdexcept>

#include "autodiff/op_util.hpp"

namespace mdpo::ad {

namespace {

// log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), with softplus(-2u) = max(-2u, 0) +
// log1p(exp(-|2u|)): finite for any finite u.
template <class A>
auto log_sech2(const A& u) {
  using T = typename A::Scalar;
  return T(2) * (T(std::log(2.0)) - u - ((T(-2) * u).max(T(0)) + (T(-2) * u.abs()).exp().log1p()));
}

template <class T>
struct SquashEps {
  T eps, log_eps;
};

}  // namespace

template <class T>
Var<T> tanh_gaussian_log_prob(Var<T> u, Var<T> mu, Var<T> log_std, T squash_eps) {
  static constexpr OpTag op{"tanh_gaussian_log_prob"};
  detail::require_same_shape(op.name, u, mu);
  detail::require_same_shape(op.name, u, log_std);
  if (!(squash_eps >= T(0))) throw std::invalid_argument("tanh_gaussian_log_prob: squash_eps < 0");
  Tape<T>& t = u.tape();
  const T log_eps = squash_eps > T(0) ? T(std::log(squash_eps)) : T(0);
  Var<T> y = t.record(op, u.rows(), u.cols(), {u, mu, log_std}, [](Tape<T>& t, const Node<T>& n) {
    const SquashEps<T>& e = state_of<SquashEps<T>>(n);
    Node<T>& u = t.node(n.in[0]);
    Node<T>& mu = t.node(n.in[1]);
    Node<T>& s = t.node(n.in[2]);
    auto g = n.adj.array();
    auto z = n.saved.array();  // (u - mu) / sigma
    auto z_over_sigma = z * (-s.value.array()).exp();
    // dl/du = -z/sigma + 2 tanh(u) w (2 tanh u = -d/du log(1 - tanh(u)^2)), where
    // w = sech^2 / (sech^2 + eps) = sigmoid(log sech^2 - log eps) is 1 for eps = 0.
    if (u.needs_grad) {
      auto uv = u.value.array();
      if (e.eps > T(0)) {
        auto w = T(1) / (T(1) + (e.log_eps - log_sech2(uv)).exp());
        u.adj.array() += g * (T(2) * uv.tanh() * w - z_over_sigma);
      } else {
        u.adj.array() += g * (T(2) * uv.tanh() - z_over_sigma);
      }
    }
    if (mu.needs_grad) mu.adj.array() += g * z_over_sigma;       // dl/dmu = z / sigma
    if (s.needs_grad) s.adj.array() += g * (z.square() - T(1));  // dl/dlog_std = z^2 - 1
  });
  t.set_state(y, SquashEps<T>{squash_eps, log_eps});
  MatrixMap<T>& z = t.save(y, u.rows(), u.cols());
  auto uv = u.value().array();
  z.array() = (uv - mu.value().array()) * (-log_std.value().array()).exp();
  const T half_log_2pi = T(0.5 * std::log(2.0 * M_PI));
  auto gauss = T(-0.5) * z.array().square() - log_std.value().array() - half_log_2pi;
  if (squash_eps > T(0)) {
    // log(1 - tanh(u)^2 + eps) = logaddexp(log sech^2, log eps) >= log eps: the squash term
    // -log(...) is at most -log eps.
    auto a = log_sech2(uv);
    auto log_squash = a.max(log_eps) + (-(a - log_eps).abs()).exp().log1p();
    detail::out(y).array() = gauss - log_squash;
  } else {
    detail::out(y).array() = gauss - log_sech2(uv);
  }
  return y;
}

template Var<float> tanh_gaussian_log_prob(Var<float>, Var<float>, Var<float>, float);
template Var<double> tanh_gaussian_log_prob(Var<double>, Var<double>, Var<double>, double);

}  // namespace mdpo::ad
