// --bregman-step-at-least-lambda: each update's Bregman coefficient c_k = max(c, lambda)
// (examples/results/auto_step_bound). The loss it gives, its gradients, and why: the exact step
// of the policy loss diverges once lambda > 2c.
#include <algorithm>
#include <cmath>
#include <vector>

#include "fixture.hpp"

namespace mdpo::rl::test {
namespace {

double policy_loss(Fixture& f, const MdpoCoefficients<double>& k) {
  Tape<double> t;
  V obs = t.input(f.batch.obs);
  PolicyDist<double> old = f.old_policy.dist(t, obs, Grad::kFrozen);
  return mdpo_policy_loss<double>(t, obs, f.sample(t), old, f.q1, k).item();
}

TEST_CASE("MDPO step at least lambda: the paper's loss for lambda <= c, SAC's actor loss above") {
  Fixture f;
  MdpoCoefficients<double> k;
  k.bregman_step = 0.4;
  k.policy_reg = 0;
  for (double lambda : {0.05, 0.4}) {  // at or below c: c_k = c, the same loss to the last bit
    CAPTURE(lambda);
    k.lambda_ = lambda;
    k.step_at_least_lambda = false;
    const double paper = policy_loss(f, k);
    k.step_at_least_lambda = true;
    CHECK(bregman_coefficient(k) == 0.4);
    CHECK(policy_loss(f, k) == paper);
  }
  k.lambda_ = 1.0;  // above c: c_k = lambda, the old-policy term's weight q (lambda - c_k) is 0
  k.step_at_least_lambda = false;
  CHECK(bregman_coefficient(k) == 0.4);
  const double paper = policy_loss(f, k);
  k.step_at_least_lambda = true;
  CHECK(bregman_coefficient(k) == 1.0);
  const double bounded = policy_loss(f, k);
  Tape<double> t;
  V obs = t.input(f.batch.obs);
  const double sac = sac_actor_loss<double>(t, obs, f.sample(t), f.q1, f.q1, 1.0).item();
  CHECK(bounded == doctest::Approx(sac).epsilon(1e-14));
  CHECK(std::abs(bounded - paper) > 1e-3);  // pi_k differs from pi: the paper's c = 0.4 differs
}

TEST_CASE("MDPO step at least lambda: gradients in the actor, none into pi_k or Q1") {
  Fixture f;
  MdpoCoefficients<double> k;
  k.bregman_step = 0.4;
  k.lambda_ = 1.0;
  k.step_at_least_lambda = true;
  auto loss = [&](Tape<double>& t) {
    V obs = t.input(f.batch.obs);
    PolicyDist<double> old = f.old_policy.dist(t, obs, Grad::kFrozen);
    return mdpo_policy_loss<double>(t, obs, f.sample(t), old, f.q1, k);
  };
  expect_gradients("mdpo policy, c_k = lambda", loss, f.policy.parameters());
  Tape<double> t;
  t.backward(loss(t));
  CHECK(all_zero(f.old_policy.parameters()));
  CHECK(all_zero(f.q1.parameters()));
}

// The policy loss over a categorical pi at one state, with the per-action terms of
// mdpo_policy_loss at q = 1: sum_a pi(a) (c log pi(a) + (lambda - c) log pi_k(a) - Q(a)).
double categorical_loss(const std::vector<double>& log_pi, const std::vector<double>& log_pi_k,
                        const std::vector<double>& q, double c, double lambda) {
  double j = 0;
  for (std::size_t a = 0; a < q.size(); ++a) {
    j += std::exp(log_pi[a]) * (c * log_pi[a] + (lambda - c) * log_pi_k[a] - q[a]);
  }
  return j;
}

void normalize(std::vector<double>& log_pi) {
  double top = log_pi[0], sum = 0;
  for (double l : log_pi) top = std::max(top, l);
  for (double l : log_pi) sum += std::exp(l - top);
  for (double& l : log_pi) l -= top + std::log(sum);
}

// The loss's exact minimizer: log pi = (1 - lambda/c) log pi_k + Q/c, normalized.
std::vector<double> exact_step(const std::vector<double>& log_pi_k, const std::vector<double>& q,
                               double c, double lambda) {
  std::vector<double> next(q.size());
  for (std::size_t a = 0; a < q.size(); ++a) next[a] = (1 - lambda / c) * log_pi_k[a] + q[a] / c;
  normalize(next);
  return next;
}

// max_a |log pi(a) - log pi*(a)| after `steps` exact steps from the uniform policy, pi* =
// softmax(Q / lambda) the soft-optimal policy; c_k from bregman_coefficient.
double error_after(int steps, double c, double lambda, bool at_least_lambda) {
  const std::vector<double> q = {1.0, 0.3, -0.5, 0.8, -1.2};
  MdpoCoefficients<double> k;
  k.bregman_step = c;
  k.lambda_ = lambda;
  k.step_at_least_lambda = at_least_lambda;
  std::vector<double> log_pi(q.size(), 0.0), best(q.size());
  normalize(log_pi);
  for (int i = 0; i < steps; ++i) log_pi = exact_step(log_pi, q, bregman_coefficient(k), lambda);
  for (std::size_t a = 0; a < q.size(); ++a) best[a] = q[a] / lambda;
  normalize(best);
  double e = 0;
  for (std::size_t a = 0; a < q.size(); ++a) e = std::max(e, std::abs(log_pi[a] - best[a]));
  return e;
}

TEST_CASE("MDPO's exact step: contracts for lambda < 2c, diverges above, c_k = lambda fixes it") {
  // The closed form is the loss's minimizer: no perturbation on the simplex lowers it.
  const std::vector<double> q = {1.0, 0.3, -0.5, 0.8, -1.2};
  std::vector<double> log_pi_k = {-1.0, -2.0, -1.5, -0.7, -3.0};
  normalize(log_pi_k);
  const std::vector<double> step = exact_step(log_pi_k, q, 0.4, 1.0);
  const double at_step = categorical_loss(step, log_pi_k, q, 0.4, 1.0);
  for (int i = 0; i < 20; ++i) {
    std::vector<double> other = step;
    for (std::size_t a = 0; a < q.size(); ++a) other[a] += 0.05 * std::sin(7.0 * i + 3.0 * a);
    normalize(other);
    CHECK(categorical_loss(other, log_pi_k, q, 0.4, 1.0) > at_step);
  }
  // The error is multiplied by 1 - lambda/c at each step.
  CHECK(error_after(60, 0.4, 0.3, false) < 1e-9);  // factor 0.25
  CHECK(error_after(60, 0.4, 0.7, false) < 1e-5);  // -0.75: alternates, converges
  CHECK(error_after(60, 0.4, 1.0, false) > 1e6);   // -1.5: diverges
  CHECK(error_after(1, 0.4, 1.0, true) < 1e-12);   // c_k = lambda: soft policy iteration
  CHECK(error_after(60, 0.4, 0.3, true) == error_after(60, 0.4, 0.3, false));
}

}  // namespace
}  // namespace mdpo::rl::test
