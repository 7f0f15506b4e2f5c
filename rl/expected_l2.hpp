// MDPO-Tsallis at q = 2: the expectations of its l_2 terms over the policy's own action, in
// closed form (issue 31).
//
// At q = 2 the q-logarithm is linear in the density, ln_2(x) = x - 1, so each of the paper's
// per-dimension terms is p_i(a_i) - 1, with p_i the density of the tanh-squashed Gaussian. For
// a~ = tanh(u), u ~ N(mu, sigma^2) (pi) and a second tanh-Gaussian pi_k = (mu_k, sigma_k):
//   E_pi[p_i(a~)]   = (1 + cosh(2 mu) e^(sigma^2)) / (4 sigma sqrt(pi))
//   E_pi[p_k,i(a~)] = N(mu; mu_k, S) (1 + cosh(2 m) e^(2 v)) / 2,
//     S^2 = sigma^2 + sigma_k^2,  m = (mu sigma_k^2 + mu_k sigma^2) / S^2,  v = sigma^2 sigma_k^2 /
//     S^2
// (pi(a) da = N(u) du cancels one Jacobian; the product of the two Gaussians is a scaled
// Gaussian; E[cosh^2 u] = (1 + cosh(2m) e^(2 var)) / 2 for u ~ N(m, var)). The first is the
// second at pi_k = pi.
//
// These are the same terms' expectations, not another objective: the sampled l_2(a~) is a
// single-draw estimate of them whose variance grows as e^(c sigma^2) and as cosh(2 mu), which is
// what put 1e20 into the first updates' critic losses (sigma at e^2) and 1e9-1e15 into the late
// ones (saturated means). The closed form has no draw, so no rare draw; its gradient is the
// expected gradient of the sampled term. It drops the released code's floor of each density at
// 1e-6, which only matters where a density is below 1e-6. Computed in log space:
// log cosh x = x + softplus(-2x) - log 2.
#pragma once

#include "rl/policy.hpp"

namespace mdpo::rl {

// sum_i (E_pi[p_i(a~_i)] - 1): E_{a~pi}[l_2(a~|s; pi)], B x 1.
template <class T>
Var<T> expected_l2(const PolicyDist<T>& pi);

// sum_i (E_pi[p_k,i(a~_i)] - 1): E_{a~pi}[l_2(a~|s; pi_k)], B x 1 (pi_k frozen by the caller).
template <class T>
Var<T> expected_l2_cross(const PolicyDist<T>& pi, const PolicyDist<T>& old);

}  // namespace mdpo::rl
