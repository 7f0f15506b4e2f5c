#include "rl/expected_l2.hpp"

#include <cmath>

namespace mdpo::rl {

namespace {

// log cosh x = x + softplus(-2x) - log 2, finite for every finite x.
template <class T>
Var<T> log_cosh(Var<T> x) {
  return x + ad::softplus(T(-2) * x) - T(std::log(2.0));
}

// log(1 + cosh(2m) e^(2 var)) - log 2 = log E[cosh^2 u], u ~ N(m, var): stable in log space.
template <class T>
Var<T> log_mean_cosh2(Var<T> m, Var<T> var) {
  return ad::softplus(log_cosh(T(2) * m) + T(2) * var) - T(std::log(2.0));
}

}  // namespace

template <class T>
Var<T> expected_l2(const PolicyDist<T>& pi) {
  // log E_pi[p_i] = log E[cosh^2 u; N(mu, sigma^2 / 2)] - log(2 sigma sqrt(pi)), the square of
  // N(u; mu, sigma) being N(u; mu, sigma / sqrt 2) / (2 sigma sqrt(pi)).
  Var<T> var = T(0.5) * ad::exp(T(2) * pi.log_std);
  Var<T> log_e = log_mean_cosh2(pi.mu, var) - pi.log_std - T(std::log(2.0 * std::sqrt(M_PI)));
  return ad::row_sum(ad::exp(log_e) - T(1));
}

template <class T>
Var<T> expected_l2_cross(const PolicyDist<T>& pi, const PolicyDist<T>& old) {
  // N(u; mu, s) N(u; mu_k, s_k) = N(mu; mu_k, S) N(u; m, v) with S^2 = s^2 + s_k^2,
  // m = (mu s_k^2 + mu_k s^2) / S^2, v = s^2 s_k^2 / S^2.
  Var<T> s2 = ad::exp(T(2) * pi.log_std), sk2 = ad::exp(T(2) * old.log_std);
  Var<T> total = s2 + sk2;
  Var<T> m = (pi.mu * sk2 + old.mu * s2) / total;
  Var<T> v = s2 * sk2 / total;
  Var<T> log_n =
      T(-0.5) * ad::square(pi.mu - old.mu) / total - T(0.5) * ad::log(T(2 * M_PI) * total);
  return ad::row_sum(ad::exp(log_n + log_mean_cosh2(m, v)) - T(1));
}

template Var<float> expected_l2(const PolicyDist<float>&);
template Var<double> expected_l2(const PolicyDist<double>&);
template Var<float> expected_l2_cross(const PolicyDist<float>&, const PolicyDist<float>&);
template Var<double> expected_l2_cross(const PolicyDist<double>&, const PolicyDist<double>&);

}  // namespace mdpo::rl
