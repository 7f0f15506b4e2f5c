// The headline tests: finite differences in double for every loss with respect to every
// parameter group it touches, with fixed noise; and no gradient where none may go.
#include "fixture.hpp"

namespace mdpo::rl::test {
namespace {

TEST_CASE("SAC critic loss: gradients in Q1 and Q2, none into the policy or the targets") {
  Fixture f;
  auto loss = [&](Tape<double>& t) {
    return sac_critic_loss<double>(t, f.batch, f.policy, {f.q1, f.q2, f.q1_target, f.q2_target},
                                   0.3, 0.99, f.eps_next);
  };
  expect_gradients("sac critic / q1", loss, f.q1.parameters());
  expect_gradients("sac critic / q2", loss, f.q2.parameters());
  Tape<double> t;
  t.backward(loss(t));
  CHECK(all_zero(f.policy.parameters()));
  CHECK(all_zero(f.q1_target.parameters()));
  CHECK(all_zero(f.q2_target.parameters()));
}

TEST_CASE("SAC actor loss: gradients in the actor, the critics stay frozen") {
  Fixture f;
  auto loss = [&](Tape<double>& t) {
    return sac_actor_loss<double>(t, t.input(f.batch.obs), f.sample(t), f.q1, f.q2, 0.3);
  };
  expect_gradients("sac actor", loss, f.policy.parameters());
  Tape<double> t;
  t.backward(loss(t));
  CHECK(all_zero(f.q1.parameters()));
  CHECK(all_zero(f.q2.parameters()));
}

TEST_CASE("entropy coefficient loss (alpha, lambda): gradient in log c, both forms") {
  for (CoefLossForm form : {CoefLossForm::kLog, CoefLossForm::kDirect}) {
    Fixture f;
    auto loss = [&](Tape<double>& t) {
      return entropy_coef_loss<double>(t, f.log_coef, f.sample(t).log_prob, -kAct, form);
    };
    expect_gradients("entropy coefficient", loss, nn::ParameterSet<double>{&f.log_coef});
    Tape<double> t;
    t.backward(loss(t));
    CHECK(all_zero(f.policy.parameters()));  // the log pi term is a constant here
  }
}

TEST_CASE("q_log: gradients in its input for q in {1, 1.5, 2}, floored or plain") {
  for (double q : {1.0, 1.5, 2.0}) {
    // Per-dimension log-densities between -5 and 2, away from the floor log 1e-6.
    ad::GradCheckResult r = ad::check_gradients(
        "q_log", [q](Tape<double>&, const std::vector<V>& v) { return q_log(v[0], q); },
        {ad::random_matrix(6, 3, 9, -5, 2)});
    INFO(r.report());
    CHECK(r.passed);
  }
  // The plain log, and the floored one across the floor: entries from -30 to 2, none within
  // the differences' step of log 1e-6 = -13.8 (the clamp's kink).
  M l = ad::random_matrix(6, 3, 10, -30, 2);
  for (Index e = 0; e < l.size(); ++e) {
    if (std::abs(l(e) - std::log(1e-6)) < 0.1) l(e) -= 1;
  }
  for (LogType type : {LogType::kQLog, LogType::kLog}) {
    ad::GradCheckResult r = ad::check_gradients(
        "q_log", [type](Tape<double>&, const std::vector<V>& v) { return q_log(v[0], 1.0, type); },
        {l});
    INFO(r.report());
    CHECK(r.passed);
  }
}

TEST_CASE("MDPO policy loss: gradients in the actor, KL and Tsallis, no gradient into pi_k or Q1") {
  for (double q : {1.0, 1.5, 2.0}) {
    Fixture f;
    MdpoCoefficients<double> k;
    k.bregman_step = 0.4;
    k.lambda_ = 0.2;
    k.tsallis_q = q;
    k.old_term_scale = q;
    auto loss = [&](Tape<double>& t) {
      V obs = t.input(f.batch.obs);
      PolicyDist<double> old = f.old_policy.dist(t, obs, Grad::kFrozen);
      return mdpo_policy_loss<double>(t, obs, f.sample(t), old, f.q1, k);
    };
    expect_gradients("mdpo policy q=" + std::to_string(q), loss, f.policy.parameters());
    Tape<double> t;
    t.backward(loss(t));
    CHECK(all_zero(f.old_policy.parameters()));
    CHECK(all_zero(f.q1.parameters()));
  }
}

// --policy-q min: the loss takes min(Q1, Q2)(s, a~) in Q1's place, so at one sample it differs
// from Q1's loss by exactly mean(Q1 - min(Q1, Q2)), and its gradient reaches the actor through
// whichever critic is the smaller at each state, never the critics themselves.
TEST_CASE("MDPO policy loss on min(Q1, Q2): Q1's loss shifted by mean(Q1 - min), gradients") {
  Fixture f;
  MdpoCoefficients<double> k;
  k.lambda_ = 0.2;
  auto loss = [&](Tape<double>& t, bool min_q) {
    V obs = t.input(f.batch.obs);
    PolicyDist<double> old = f.old_policy.dist(t, obs, Grad::kFrozen);
    return mdpo_policy_loss<double>(t, obs, f.sample(t), old, f.q1, k, nullptr,
                                    min_q ? &f.q2 : nullptr);
  };
  Tape<double> t;
  const double j_q1 = loss(t, false).item(), j_min = loss(t, true).item();
  V obs = t.input(f.batch.obs);
  const M q = q_values<double>(t, f.q1, f.q2, obs, f.sample(t).action, Grad::kFrozen).value();
  const M q1 = q.col(0), q_min = q.rowwise().minCoeff();
  REQUIRE((q.col(0).array() < q.col(1).array()).any());  // both branches of the min are taken
  REQUIRE((q.col(0).array() > q.col(1).array()).any());
  CHECK(j_min - j_q1 == doctest::Approx((q1 - q_min).mean()).epsilon(1e-12));
  expect_gradients(
      "mdpo policy min(Q1, Q2)", [&](Tape<double>& tt) { return loss(tt, true); },
      f.policy.parameters());
  Tape<double> t2;
  t2.backward(loss(t2, true));
  CHECK(all_zero(f.q1.parameters()));
  CHECK(all_zero(f.q2.parameters()));
}

TEST_CASE("MDPO critic loss: gradients in Q1, Q2 and V, none into V_target or the policy") {
  for (double q : {1.0, 2.0}) {
    Fixture f;
    Net q1_const = f.q1, q2_const = f.q2;  // the V target's critics, held fixed
    MdpoCoefficients<double> k;
    k.lambda_ = 0.2;
    k.tsallis_q = q;
    auto loss = [&](Tape<double>& t) {
      return mdpo_critic_loss<double>(t, f.batch, f.sample(t),
                                      {f.q1, f.q2, f.v, f.v_target, &q1_const, &q2_const}, k, 0.99);
    };
    expect_gradients("mdpo critic / q1", loss, f.q1.parameters());
    expect_gradients("mdpo critic / q2", loss, f.q2.parameters());
    expect_gradients("mdpo critic / v", loss, f.v.parameters());
    Tape<double> t;
    t.backward(loss(t));
    CHECK(all_zero(f.v_target.parameters()));
    CHECK(all_zero(f.policy.parameters()));
  }
}

TEST_CASE("MDPO-Auto lambda loss on the policy sample: gradient in log lambda") {
  Fixture f;
  ad::Param<double> log_lambda("log_lambda", 1, 1);
  log_lambda.value(0) = std::log(1.0);
  expect_gradients(
      "lambda",
      [&](Tape<double>& t) {
        return entropy_coef_loss<double>(t, log_lambda, f.sample(t).log_prob, -kAct);
      },
      nn::ParameterSet<double>{&log_lambda});
}

TEST_CASE("losses: a bad batch or coefficient is an error") {
  Fixture f;
  Tape<double> t;
  f.batch.rewards = M::Zero(kBatch + 1, 1);
  CHECK_THROWS_AS(
      sac_critic_loss<double>(t, f.batch, f.policy, {f.q1, f.q2, f.q1_target, f.q2_target}, 0.2,
                              0.99, f.eps_next),
      std::invalid_argument);
  CHECK_THROWS_WITH_AS(q_log(t.input(M::Zero(2, 2)), 2.5),
                       "q_log: tsallis_q must be in [1, 2], got 2.500000", std::invalid_argument);
  CHECK_THROWS_WITH_AS(q_log(t.input(M::Zero(2, 2)), 2.0, LogType::kLog),
                       "q_log: the plain log needs tsallis_q 1", std::invalid_argument);
  ad::Param<double> wide("c", 1, 2);
  CHECK_THROWS_AS(entropy_coef_loss<double>(t, wide, t.input(M::Zero(2, 1)), -2.0),
                  std::invalid_argument);
}

}  // namespace
}  // namespace mdpo::rl::test
