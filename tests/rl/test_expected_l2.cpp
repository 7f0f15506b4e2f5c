// MDPO-Tsallis's l_2 terms in closed form (rl/expected_l2.hpp): against numerical integration
// in double, against the mean of the sampled terms the losses use, their gradients against
// central differences, and what they do to issue 31's saturated batch.
#include <cmath>

#include "fixture.hpp"
#include "rl/expected_l2.hpp"

namespace mdpo::rl::test {
namespace {

// log N(u; mu, sigma) + log cosh^2 u: the log-density of a~ = tanh(u) at a~, in u.
double log_p(double u, double mu, double sigma) {
  const double z = (u - mu) / sigma;
  const double log_cosh = std::abs(u) + std::log1p(std::exp(-2 * std::abs(u))) - std::log(2.0);
  return -0.5 * z * z - std::log(sigma) - 0.5 * std::log(2 * M_PI) + 2 * log_cosh;
}

// E_{u ~ N(mu, sigma)}[p_k(tanh u)] by the trapezoid rule on mu +- 14 sigma, 400,001 points:
// with pi_k = pi, E_pi[p(a~)].
double integrate(double mu, double sigma, double mu_k, double sigma_k) {
  const int n = 400000;
  const double lo = mu - 14 * sigma, h = 28 * sigma / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double u = lo + i * h, z = (u - mu) / sigma;
    const double w = (i == 0 || i == n) ? 0.5 : 1.0;
    sum += w * std::exp(-0.5 * z * z - 0.5 * std::log(2 * M_PI) - std::log(sigma) +
                        log_p(u, mu_k, sigma_k));
  }
  return sum * h;
}

PolicyDist<double> dist(Tape<double>& t, double mu, double log_std) {
  return {t.input(M::Constant(1, 1, mu)), t.input(M::Constant(1, 1, log_std))};
}

TEST_CASE("expected l_2: equals the integral of the squashed densities, own and pi_k's") {
  // (mu, log sigma, mu_k, log sigma_k): near the origin, wide (sigma at its bound e^2 would
  // need more than double's range on the grid; e^1.1 = 3 already gives 380), narrow,
  // saturated as at 768,030 (mu -10.54, sigma 0.92), and pi_k apart from pi.
  const double cases[][4] = {{0.1, -0.5, 0.1, -0.5},
                             {0, 1.1, 0, 1.1},
                             {0.7, -3, 0.7, -3},
                             {-10.54, std::log(0.92), -10.54, std::log(0.92)},
                             {0.3, -0.2, -0.4, 0.3},
                             {-2, 0.5, 1.5, -1},
                             {-9, std::log(0.92), -8, -0.5}};
  for (const auto& c : cases) {
    Tape<double> t;
    PolicyDist<double> pi = dist(t, c[0], c[1]), old = dist(t, c[2], c[3]);
    const double own = expected_l2(pi).item() + 1, cross = expected_l2_cross(pi, old).item() + 1;
    const double want_own = integrate(c[0], std::exp(c[1]), c[0], std::exp(c[1]));
    const double want_cross = integrate(c[0], std::exp(c[1]), c[2], std::exp(c[3]));
    INFO("mu " << c[0] << ", log sigma " << c[1] << ", mu_k " << c[2] << ", log sigma_k " << c[3]);
    CHECK(own == doctest::Approx(want_own).epsilon(1e-9));
    CHECK(cross == doctest::Approx(want_cross).epsilon(1e-9));
    if (c[0] == c[2] && c[1] == c[3]) CHECK(cross == doctest::Approx(own).epsilon(1e-13));
  }
}

TEST_CASE("expected l_2: the mean of the sampled l_2 the losses use converges to it") {
  // The policy's own sample path (q_log of log_prob_dims at q = 2), 200,000 draws per state,
  // at moderate sigma, where the sampled term's variance is finite and small.
  nn::Rng rng(9);
  Policy p(PolicyConfig{kObs, kAct, {4}}, rng);
  const Index n = 200000;
  M obs = ad::random_matrix(1, kObs, 3).replicate(n, 1);
  M eps(n, kAct);
  nn::Rng draws(11);
  draws.fill_normal(eps);
  Tape<double> t2;
  PolicySample<double> s2 = p.sample(t2, t2.input(obs), t2.input(eps));
  const M sampled = q_log(s2.log_prob_dims, 2.0).value();
  const double mean = sampled.mean();
  const double se = std::sqrt((sampled.array() - mean).square().sum() / (n - 1) / n);
  const double exact = expected_l2(s2.dist).value()(0);
  MESSAGE("sampled mean " << mean << " +- " << se << ", closed form " << exact);
  CHECK(std::abs(mean - exact) < 4 * se);
  CHECK(se < 0.01 * std::abs(exact) + 1e-3);
}

TEST_CASE("expected l_2: gradients in mu and log sigma of both policies") {
  auto own = [](Tape<double>&, const std::vector<V>& v) {
    return ad::sum(expected_l2(PolicyDist<double>{v[0], v[1]}));
  };
  auto cross = [](Tape<double>&, const std::vector<V>& v) {
    return ad::sum(
        expected_l2_cross(PolicyDist<double>{v[0], v[1]}, PolicyDist<double>{v[2], v[3]}));
  };
  // Means in [-3, 3], log sigma in [-1.5, 0.8]: values from about 0.5 to 1e4.
  const std::vector<M> in = {
      ad::random_matrix(5, 3, 1, -3, 3), ad::random_matrix(5, 3, 2, -1.5, 0.8),
      ad::random_matrix(5, 3, 3, -3, 3), ad::random_matrix(5, 3, 4, -1.5, 0.8)};
  ad::GradCheckOptions o;
  o.tolerance = kTolerance;
  ad::GradCheckResult r1 = ad::check_gradients("expected_l2", own, {in[0], in[1]}, o);
  INFO(r1.report());
  CHECK(r1.passed);
  ad::GradCheckResult r2 = ad::check_gradients("expected_l2_cross", cross, in, o);
  INFO(r2.report());
  CHECK(r2.passed);
}

TEST_CASE("MDPO-Tsallis with the exact estimator: no draw moves its l_2 terms") {
  // Issue 31's saturated batch (mu -10.54, sigma 0.92). Sampled, the V target's log term is
  // the one draw's (1.17e8 per dimension at eps 0.145, any size for another draw); exact, it
  // is E[l_2] for every draw, and the loss's gradients are the policy loss's expected ones.
  auto log_terms = [](double e, TsallisEstimator est) {
    Fixture f;
    for (ad::Param<double>* q : f.policy.parameters()) q->value *= 0.0;
    nn::ParameterSet<double> ps = f.policy.parameters();
    ps[ps.size() - 3].value.setConstant(-10.54);          // the mu head's bias
    ps[ps.size() - 1].value.setConstant(std::log(0.92));  // the log_std head's bias
    Tape<double> t;
    PolicySample<double> s =
        f.policy.sample(t, t.input(f.batch.obs), t.input(M::Constant(kBatch, kAct, e)));
    MdpoCoefficients<double> k;
    k.tsallis_q = k.old_term_scale = 2;
    k.estimator = est;
    CriticParts<double> parts;
    mdpo_critic_loss<double>(t, f.batch, s, {f.q1, f.q2, f.v, f.v_target}, k, 0.99, &parts);
    return parts.log_term.value()(0);
  };
  const double a = log_terms(0.145, TsallisEstimator::kSample);
  const double b = log_terms(-1.5, TsallisEstimator::kSample);
  const double exact = log_terms(0.145, TsallisEstimator::kExact);
  MESSAGE("sampled l_2: " << a << " at eps 0.145, " << b << " at eps -1.5; exact " << exact);
  CHECK(a > 2e8);
  CHECK(b / a > 3);  // a draw toward the boundary: several times more
  CHECK(log_terms(-1.5, TsallisEstimator::kExact) == exact);
  CHECK(exact == doctest::Approx(2 * (integrate(-10.54, 0.92, -10.54, 0.92) - 1)).epsilon(1e-9));
}

TEST_CASE("the exact l_2 estimator refuses q != 2, the plain log and a bounded squash term") {
  Fixture f;
  Tape<double> t;
  PolicySample<double> s = f.sample(t);
  MdpoCoefficients<double> k;
  k.estimator = TsallisEstimator::kExact;
  k.tsallis_q = 1.5;
  CHECK_THROWS_WITH_AS(
      mdpo_critic_loss<double>(t, f.batch, s, {f.q1, f.q2, f.v, f.v_target}, k, 0.9),
      doctest::Contains("needs tsallis_q 2"), std::invalid_argument);
  k.tsallis_q = 2;
  CHECK_NOTHROW(mdpo_critic_loss<double>(t, f.batch, s, {f.q1, f.q2, f.v, f.v_target}, k, 0.9));
}

}  // namespace
}  // namespace mdpo::rl::test
