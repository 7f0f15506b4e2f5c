// The tanh-Gaussian policy: shapes, the log-density, its gradients, no NaN at the extremes,
// the log_std bounds and action scaling.
#include <cmath>

#include "fixture.hpp"

namespace mdpo::rl::test {
namespace {

TEST_CASE("policy: sample shapes, a = tanh(u), log pi = sum of the per-dimension terms") {
  Fixture f;
  Tape<double> t;
  PolicySample<double> s = f.sample(t);
  CHECK(s.u.rows() == kBatch);
  CHECK(s.u.cols() == kAct);
  CHECK(s.log_prob.cols() == 1);
  CHECK(s.action.value() == s.u.value().array().tanh().matrix());
  CHECK(s.u.value().isApprox(
      (s.dist.mu.value().array() + s.dist.log_std.value().array().exp() * f.eps.array()).matrix()));
  for (Index i = 0; i < kBatch; ++i) {
    double lp = 0;
    for (Index j = 0; j < kAct; ++j) {
      const double sd = std::exp(s.dist.log_std.value()(i, j)), e = f.eps(i, j);
      const double a = std::tanh(s.u.value()(i, j));
      lp += -0.5 * e * e - std::log(sd) - 0.5 * std::log(2 * M_PI) - std::log(1 - a * a);
    }
    CHECK(s.log_prob.value()(i) == doctest::Approx(lp).epsilon(1e-10));
  }
  CHECK(f.policy.deterministic_action(t, t.input(f.batch.obs)).value() ==
        s.dist.mu.value().array().tanh().matrix());
}

TEST_CASE("policy: gradients of log pi and of the action in every actor parameter") {
  Fixture f;
  expect_gradients(
      "log pi", [&](Tape<double>& t) { return f.sample(t).log_prob; }, f.policy.parameters());
  expect_gradients(
      "action", [&](Tape<double>& t) { return f.sample(t).action; }, f.policy.parameters());
  Policy smooth(PolicyConfig{kObs, kAct, {8, 8}, LogStdBound::kTanh}, f.rng);
  expect_gradients(
      "log pi (tanh-bounded log_std)",
      [&](Tape<double>& t) {
        return smooth.sample(t, t.input(f.batch.obs), t.input(f.eps)).log_prob;
      },
      smooth.parameters());
}

// A policy whose heads output exactly the given mu and raw log_std for any state.
Policy constant_policy(double mu, double raw_log_std, LogStdBound bound, nn::Rng& rng,
                       double log_std_max = 2, double log_std_min = kClampLogStdMin) {
  Policy p(PolicyConfig{kObs, kAct, {4}, bound, 0, 0, log_std_max, log_std_min}, rng);
  nn::ParameterSet<double> ps = p.parameters();
  ps[2].value.setZero();  // mu head weight
  ps[3].value.setConstant(mu);
  ps[4].value.setZero();  // log_std head weight
  ps[5].value.setConstant(raw_log_std);
  return p;
}

TEST_CASE("policy: no NaN or Inf for |u| up to 50 and log_std at both bounds") {
  nn::Rng rng(1);
  for (double mu : {-50.0, -3.0, 0.0, 3.0, 50.0}) {
    for (double raw : {-100.0, -20.0, 2.0, 100.0}) {
      for (LogStdBound bound : {LogStdBound::kClamp, LogStdBound::kTanh}) {
        Policy p = constant_policy(mu, raw, bound, rng);
        for (ad::Param<double>* q : p.parameters()) q->zero_grad();
        Tape<double> t;
        M eps = ad::random_matrix(kBatch, kAct, 3, -3, 3);
        PolicySample<double> s =
            p.sample(t, t.input(ad::random_matrix(kBatch, kObs, 2)), t.input(eps));
        INFO("mu " << mu << ", raw log_std " << raw);
        CHECK(s.log_prob.value().allFinite());
        CHECK(s.action.value().allFinite());
        CHECK(s.action.value().cwiseAbs().maxCoeff() <= 1.0);
        t.backward(ad::mean(s.log_prob + ad::row_sum(s.action)));
        for (ad::Param<double>* q : p.parameters()) CHECK(q->grad.allFinite());
      }
    }
  }
}

// Issue 31's failing case: the paper sweep's MDPO-Tsallis seed 0 at env step 768,030, a state
// whose pre-squash mean is -10.54 with sigma 0.92 and a typical draw (eps 0.145). Its l_2 was
// 1.17e8, lambda l_2 = 2.3e7 in the V target. With --mean-bound 9 the mean is -9 and l_2 falls
// by the factor cosh^2 gives, e^(2 * 1.54) ~ 20 at least; inside the bound nothing changes.
TEST_CASE("policy: --mean-bound clamps a saturated mean and bounds MDPO-Tsallis's l_2 there") {
  nn::Rng rng(3);
  auto l2_of = [&](double mu, double bound) {
    Policy p(PolicyConfig{kObs, kAct, {4}, LogStdBound::kClamp, 0, bound}, rng);
    nn::ParameterSet<double> ps = p.parameters();
    ps[2].value.setZero();  // mu head weight
    ps[3].value.setConstant(mu);
    ps[4].value.setZero();  // log_std head weight
    ps[5].value.setConstant(std::log(0.92));
    Tape<double> t;
    M eps = M::Constant(kBatch, kAct, 0.145);
    PolicySample<double> s = p.sample(t, t.input(ad::random_matrix(kBatch, kObs, 4)), t.input(eps));
    const double l2 = q_log(s.log_prob_dims, 2.0).value()(0, 0);
    return std::pair{l2, s.dist.mu.value()(0, 0)};
  };
  const auto [raw, raw_mu] = l2_of(-10.54, 0);
  const auto [bounded, bounded_mu] = l2_of(-10.54, 9);
  MESSAGE("l_2 at mu -10.54: " << raw << " unbounded, " << bounded << " with --mean-bound 9");
  CHECK(raw_mu == -10.54);
  CHECK(bounded_mu == -9);
  CHECK(raw > 2e8);      // 1.17e8 in each of the 2 dimensions, as in the real event
  CHECK(bounded < 1e8);  // e^(2 * 9) scale per dimension, not e^(2 * 10.54)
  CHECK(raw / bounded > 20);
  const auto [inside, inside_mu] = l2_of(-3.0, 9);
  CHECK(inside == l2_of(-3.0, 0).first);  // the paper's loss, unchanged inside the bound
  CHECK(inside_mu == -3.0);
}

TEST_CASE("policy: log_std bounds, clamp [-20, 2] or tanh-squashed into [-5, 2]") {
  nn::Rng rng(2);
  Tape<double> t;
  V obs = t.input(ad::random_matrix(kBatch, kObs, 4));
  CHECK(constant_policy(0, -100, LogStdBound::kClamp, rng)
            .dist(t, obs)
            .log_std.value()
            .isConstant(-20));
  CHECK(
      constant_policy(0, 100, LogStdBound::kClamp, rng).dist(t, obs).log_std.value().isConstant(2));
  CHECK(constant_policy(0, 0.5, LogStdBound::kClamp, rng)
            .dist(t, obs)
            .log_std.value()
            .isConstant(0.5));
  CHECK(constant_policy(0, -100, LogStdBound::kTanh, rng)
            .dist(t, obs)
            .log_std.value()
            .isConstant(-5));
  CHECK(
      constant_policy(0, 100, LogStdBound::kTanh, rng).dist(t, obs).log_std.value().isConstant(2));
  CHECK(
      constant_policy(0, 0, LogStdBound::kTanh, rng).dist(t, obs).log_std.value().isConstant(-1.5));
}

TEST_CASE("policy: --log-std-max moves the top of both bounds, [-20, M] and [-5, M]") {
  nn::Rng rng(2);
  Tape<double> t;
  V obs = t.input(ad::random_matrix(kBatch, kObs, 4));
  auto log_std = [&](double raw, LogStdBound b, double top) {
    return constant_policy(0, raw, b, rng, top).dist(t, obs).log_std.value();
  };
  CHECK(log_std(100, LogStdBound::kClamp, 0).isConstant(0));
  CHECK(log_std(-0.5, LogStdBound::kClamp, 0).isConstant(-0.5));  // inside: unchanged
  CHECK(log_std(-100, LogStdBound::kClamp, 0).isConstant(-20));
  CHECK(log_std(100, LogStdBound::kTanh, 0).isConstant(0));
  CHECK(log_std(-100, LogStdBound::kTanh, 0).isConstant(-5));
  CHECK(log_std(0, LogStdBound::kTanh, 0).isConstant(-2.5));  // the middle of [-5, 0]
  CHECK(log_std(100, LogStdBound::kClamp, 2).isConstant(2));  // the default, SB3's
  CHECK_THROWS_AS(constant_policy(0, 0, LogStdBound::kClamp, rng, 2.5), std::invalid_argument);
  CHECK_THROWS_AS(constant_policy(0, 0, LogStdBound::kTanh, rng, -5), std::invalid_argument);
}

TEST_CASE("policy: --log-std-min moves the bottom of the clamp, [m, M], not tanh's -5") {
  nn::Rng rng(2);
  Tape<double> t;
  V obs = t.input(ad::random_matrix(kBatch, kObs, 4));
  auto log_std = [&](double raw, double bottom) {
    return constant_policy(0, raw, LogStdBound::kClamp, rng, 0, bottom)
        .dist(t, obs)
        .log_std.value();
  };
  CHECK(log_std(-100, -5).isConstant(-5));
  CHECK(log_std(-14.6, -5).isConstant(-5));   // Humanoid's smallest log sigma at 33k (issue 31)
  CHECK(log_std(-4.5, -5).isConstant(-4.5));  // inside: unchanged
  CHECK(log_std(100, -5).isConstant(0));
  CHECK(log_std(-100, -20).isConstant(-20));  // the default, SB3's
  CHECK_THROWS_AS(constant_policy(0, 0, LogStdBound::kClamp, rng, 0, 0), std::invalid_argument);
  CHECK_THROWS_AS(constant_policy(0, 0, LogStdBound::kClamp, rng, 0, -21), std::invalid_argument);
  CHECK_THROWS_AS(constant_policy(0, 0, LogStdBound::kTanh, rng, 0, -6), std::invalid_argument);
  CHECK(constant_policy(0, -100, LogStdBound::kTanh, rng, 0, -5)  // tanh's own floor: the same
            .dist(t, obs)
            .log_std.value()
            .isConstant(-5));
}

TEST_CASE("policy: action scaling round-trips for +-1, +-0.4 and [-3, 3] bounds") {
  const double low[] = {-1, -0.4, -3}, high[] = {1, 0.4, 3};
  for (int j = 0; j < 3; ++j) {
    CHECK(to_bounds(-1, low[j], high[j]) == low[j]);  // the ends map to the ends exactly
    CHECK(to_bounds(1, low[j], high[j]) == high[j]);
    CHECK(to_bounds(0, low[j], high[j]) == 0);
    for (double a : {-0.9, -0.25, 0.3, 0.77}) {
      const double x = to_bounds(a, low[j], high[j]);
      CHECK(x == doctest::Approx(a * high[j]));  // symmetric bounds: a linear scale
      CHECK(from_bounds(x, low[j], high[j]) == doctest::Approx(a));
    }
  }
  CHECK(to_bounds(0, 1, 3) == 2);  // an asymmetric range: its midpoint
  CHECK(from_bounds(3, 1, 3) == 1);
}

TEST_CASE("policy: wrong observation or noise shapes are errors") {
  Fixture f;
  Tape<double> t;
  CHECK_THROWS_WITH_AS(f.policy.dist(t, t.input(M::Zero(2, 4))),
                       "policy: observations have 4 columns, the policy takes 3",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(f.policy.sample(t, t.input(f.batch.obs), t.input(M::Zero(5, 3))),
                       "policy: noise is 5x3, expected 5x2", std::invalid_argument);
}

}  // namespace
}  // namespace mdpo::rl::test

namespace mdpo::rl::test {
namespace {

// MDPO's policy loss on the sample and pi_k's Gaussian, either computed apart or beside each
// other as one pair graph (what the agent runs).
V policy_loss(Tape<double>& t, Fixture& f, bool beside) {
  MdpoCoefficients<double> k;
  k.lambda_ = 0.3;
  V obs = t.input(f.batch.obs), eps = t.input(f.eps);
  if (!beside) {
    PolicyDist<double> old = f.old_policy.dist(t, obs, Grad::kFrozen);
    return mdpo_policy_loss<double>(t, obs, f.policy.sample(t, obs, eps), old, f.q1, k);
  }
  PolicyDist<double> old;
  PolicySample<double> s = f.policy.sample_beside(t, obs, eps, f.old_policy, old);
  return mdpo_policy_loss<double>(t, obs, s, old, f.q1, k);
}

TEST_CASE("policy: squash_eps takes log(1 - a^2 + eps) in log pi, here and beside pi_k") {
  // mu 9 saturates tanh: 1 - a^2 is 1e-7..1e-8, where the exact and the bounded terms part.
  nn::Rng rng(3);
  Policy exact = constant_policy(9.0, -1.0, LogStdBound::kClamp, rng);
  PolicyConfig pc = exact.config();
  pc.squash_eps = 1e-6;
  Policy bounded(pc, rng);
  nn::ParameterSet<double> from = exact.parameters(), to = bounded.parameters();
  for (std::size_t i = 0; i < from.size(); ++i) to[i].value = from[i].value;
  const M obs = ad::random_matrix(kBatch, kObs, 5), eps = ad::random_matrix(kBatch, kAct, 6, -2, 2);
  Tape<double> t;
  PolicySample<double> e = exact.sample(t, t.input(obs), t.input(eps));
  PolicySample<double> b = bounded.sample(t, t.input(obs), t.input(eps));
  CHECK(b.dist.squash_eps == 1e-6);
  for (Index i = 0; i < kBatch; ++i) {
    for (Index j = 0; j < kAct; ++j) {
      const double u = e.u.value()(i, j), sech2 = 1 / (std::cosh(u) * std::cosh(u));
      const double gauss = e.log_prob_dims.value()(i, j) + std::log(sech2);
      CHECK(b.log_prob_dims.value()(i, j) ==
            doctest::Approx(gauss - std::log(sech2 + 1e-6)).epsilon(1e-12));
      CHECK(e.log_prob_dims.value()(i, j) - b.log_prob_dims.value()(i, j) > 1);
    }
  }
  // pi_k's dist computed beside the sample carries pi_k's own squash_eps.
  PolicyDist<double> old;
  PolicySample<double> s = exact.sample_beside(t, t.input(obs), t.input(eps), bounded, old);
  CHECK(s.dist.squash_eps == 0);
  CHECK(old.squash_eps == 1e-6);
  CHECK(squashed_log_prob_dims(s.u, old).value().isApprox(b.log_prob_dims.value(), 1e-12));
  expect_gradients(
      "log pi, squash_eps 1e-6, saturated",
      [&](Tape<double>& tt) { return bounded.sample(tt, tt.input(obs), tt.input(eps)).log_prob; },
      bounded.parameters());
  for (double bad : {-1e-6, 1.0}) {
    pc.squash_eps = bad;
    CHECK_THROWS_AS(Policy(pc, rng), std::invalid_argument);
  }
}

TEST_CASE("policy: sample_beside = sample and the other's dist, values and gradients") {
  for (LogStdBound bound : {LogStdBound::kClamp, LogStdBound::kTanh}) {
    Fixture f;
    f.policy = Policy(PolicyConfig{kObs, kAct, {8, 8}, bound}, f.rng);
    f.old_policy = f.policy;
    Fixture::perturb(f.old_policy.parameters(), 0.05, 21);
    auto beside = [&](Tape<double>& t) { return policy_loss(t, f, true); };
    expect_gradients("mdpo policy loss, beside", beside, f.policy.parameters());
    for (ad::Param<double>* p : f.policy.parameters()) p->zero_grad();
    for (ad::Param<double>* p : f.old_policy.parameters()) p->zero_grad();
    Tape<double> t;
    V a = policy_loss(t, f, false);
    t.backward(a);
    std::vector<M> apart;
    for (ad::Param<double>* p : f.policy.parameters()) apart.push_back(p->grad), p->zero_grad();
    V b = policy_loss(t, f, true);
    t.backward(b);
    CHECK(std::abs(a.item() - b.item()) < 1e-14);
    std::size_t i = 0;
    for (ad::Param<double>* p : f.policy.parameters()) {
      CHECK((p->grad - apart[i++]).cwiseAbs().maxCoeff() < 1e-13);
    }
    CHECK(all_zero(f.old_policy.parameters()));  // pi_k is frozen
  }
}

}  // namespace
}  // namespace mdpo::rl::test
