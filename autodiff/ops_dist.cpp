// The tanh-squashed Gaussian log-density, per action dimension.
#include <cmath>

#include "autodiff/op_util.hpp"

namespace mdpo::ad {

template <class T>
Var<T> tanh_gaussian_log_prob(Var<T> u, Var<T> mu, Var<T> log_std) {
  static constexpr OpTag op{"tanh_gaussian_log_prob"};
  detail::require_same_shape(op.name, u, mu);
  detail::require_same_shape(op.name, u, log_std);
  Tape<T>& t = u.tape();
  Var<T> y = t.record(op, u.rows(), u.cols(), {u, mu, log_std}, [](Tape<T>& t, const Node<T>& n) {
    Node<T>& u = t.node(n.in[0]);
    Node<T>& mu = t.node(n.in[1]);
    Node<T>& s = t.node(n.in[2]);
    auto g = n.adj.array();
    auto z = n.saved.array();  // (u - mu) / sigma
    auto z_over_sigma = z * (-s.value.array()).exp();
    // dl/du = -z/sigma + 2 tanh(u)   (2 tanh u = -d/du log(1 - tanh(u)^2))
    if (u.needs_grad) u.adj.array() += g * (T(2) * u.value.array().tanh() - z_over_sigma);
    if (mu.needs_grad) mu.adj.array() += g * z_over_sigma;       // dl/dmu = z / sigma
    if (s.needs_grad) s.adj.array() += g * (z.square() - T(1));  // dl/dlog_std = z^2 - 1
  });
  MatrixMap<T>& z = t.save(y, u.rows(), u.cols());
  auto uv = u.value().array();
  z.array() = (uv - mu.value().array()) * (-log_std.value().array()).exp();
  const T half_log_2pi = T(0.5 * std::log(2.0 * M_PI));
  const T log2 = T(std::log(2.0));
  // softplus(-2u) = max(-2u, 0) + log1p(exp(-|2u|)), finite for any finite u.
  auto softplus_m2u = (T(-2) * uv).max(T(0)) + (T(-2) * uv.abs()).exp().log1p();
  auto log_squash = T(2) * (log2 - uv - softplus_m2u);  // log(1 - tanh(u)^2)
  detail::out(y).array() =
      T(-0.5) * z.array().square() - log_std.value().array() - half_log_2pi - log_squash;
  return y;
}

template Var<float> tanh_gaussian_log_prob(Var<float>, Var<float>, Var<float>);
template Var<double> tanh_gaussian_log_prob(Var<double>, Var<double>, Var<double>);

}  // namespace mdpo::ad
