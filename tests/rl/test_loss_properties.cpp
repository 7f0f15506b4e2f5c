// Properties of the losses that pin down their meaning beyond their gradients.
#include <cmath>

#include "fixture.hpp"
#include "nn/adam.hpp"

namespace mdpo::rl::test {
namespace {

TEST_CASE("q_log: equals log pi at q = 1 and tends to it as q -> 1") {
  Tape<double> t;
  const M l = ad::random_matrix(8, 3, 5, -6, 1.5);  // above the floor log 1e-6
  V lv = t.input(l);
  const M plain = l.rowwise().sum();
  CHECK(q_log(lv, 1.0).value() == plain);
  // ln_q(x) = log x + (q - 1) log(x)^2 / 2 + O((q - 1)^2): the error shrinks tenfold with q - 1.
  double prev = 0;
  for (double dq : {1e-2, 1e-3, 1e-4, 1e-5}) {
    const M err = q_log(lv, 1.0 + dq).value() - plain;
    const M first_order = dq / 2 * l.array().square().matrix().rowwise().sum();
    CHECK((err - first_order).cwiseAbs().maxCoeff() < 1e3 * dq * dq);
    if (prev > 0) CHECK(prev / err.cwiseAbs().maxCoeff() == doctest::Approx(10).epsilon(0.05));
    prev = err.cwiseAbs().maxCoeff();
  }
  CHECK(prev < 1e-3);
  // q = 2: ln_2(x) = x - 1 per dimension.
  CHECK(q_log(lv, 2.0).value().isApprox((l.array().exp() - 1).matrix().rowwise().sum()));
  CHECK(q_log(lv, 1.0, LogType::kLog).value() == plain);
}

TEST_CASE("q_log: the q-log floors each dimension at log 1e-6, the plain log does not") {
  Tape<double> t;
  M l(2, 3);
  l << -1, -40, 0.5, -1e6, -2, -13;
  const double floor = std::log(1e-6);
  M want(2, 1);
  want << -1 + floor + 0.5, floor - 2 - 13;
  CHECK(q_log(t.input(l), 1.0).value().isApprox(want, 1e-15));
  CHECK(q_log(t.input(l), 1.0, LogType::kLog).value() == l.rowwise().sum());
  const M ln2 = q_log(t.input(l), 2.0).value();  // ln_2(1e-6) = 1e-6 - 1
  CHECK(ln2(1) == doctest::Approx(1e-6 - 1 + std::exp(-2.0) - 1 + std::exp(-13.0) - 1));
}

// The old-policy term (lambda - c) l(a~; theta_k) when pi_k's mean moves away from the sample:
// it grows as ((u - mu_k) / sigma_k)^2 with the plain log, so that lambda < c gives losses
// without bound (measured in the paper sweep: 1e6-1e14) and lambda > c a loss without minimum;
// the q-log's floor bounds both.
TEST_CASE("MDPO policy loss: the q-log bounds the old-policy term, the plain log does not") {
  Fixture f;
  for (double lambda : {0.1, 0.8}) {  // below and above c = 0.4
    for (LogType type : {LogType::kQLog, LogType::kLog}) {
      MdpoCoefficients<double> k;
      k.lambda_ = lambda;
      k.log_type = type;
      std::vector<double> losses;
      for (double shift : {0.0, 1e2, 1e4}) {
        Tape<double> t;
        V obs = t.input(f.batch.obs);
        PolicyDist<double> old = f.policy.dist(t, obs, Grad::kFrozen);
        old.mu = old.mu + shift;  // pi_k moved by shift (sigma_k is near 1 here)
        losses.push_back(mdpo_policy_loss<double>(t, obs, f.sample(t), old, f.q1, k).item());
      }
      INFO("lambda " << lambda << (type == LogType::kLog ? " log" : " q-log") << ": " << losses[0]
                     << " " << losses[1] << " " << losses[2]);
      const double bound = 0.4 * kAct * -std::log(1e-6);  // |lambda - c| kAct |log 1e-6| < this
      if (type == LogType::kQLog) {
        CHECK(std::abs(losses[2] - losses[0]) < 2 * bound);
        CHECK(losses[2] == doctest::Approx(losses[1]).epsilon(1e-12));  // beyond the floor
      } else {
        CHECK(std::abs(losses[2] - losses[0]) > 1e6);
        CHECK((losses[2] > losses[1]) == (lambda < 0.4));  // up for lambda < c, down above
      }
    }
  }
}

// The actor gradient of the Bregman (KL) term alone: MDPO's policy loss with lambda = 0, no
// regularizer and a Q1 that is identically zero, so J = c E[log pi_theta(a~) - log pi_k(a~)].
struct KlGradient {
  Fixture f;
  Net zero_q = f.q1;
  KlGradient() {
    for (ad::Param<double>* p : zero_q.parameters()) p->value.setZero();
    f.old_policy = f.policy;  // theta_k = theta
  }
  // Mean and standard error, per actor parameter entry, over `draws` batches of fresh noise.
  std::pair<M, M> stats(int draws) {
    MdpoCoefficients<double> k;
    k.lambda_ = 0;
    k.policy_reg = 0;
    nn::ParameterSet<double> ps = f.policy.parameters();
    const Index n = ps.scalar_count();
    M sum = M::Zero(n, 1), sum2 = M::Zero(n, 1);
    nn::Rng rng(99);
    Tape<double> t;
    Batch<double> b = f.batch;
    b.obs = ad::random_matrix(64, kObs, 3);
    for (int d = 0; d < draws; ++d) {
      M eps(64, kAct);
      rng.fill_normal(eps);
      ps.zero_grad();
      t.reset();
      V obs = t.input(b.obs);
      PolicyDist<double> old = f.old_policy.dist(t, obs, Grad::kFrozen);
      t.backward(
          mdpo_policy_loss<double>(t, obs, f.policy.sample(t, obs, t.input(eps)), old, zero_q, k));
      M g(n, 1);
      Index o = 0;
      for (ad::Param<double>* p : ps) {
        g.middleRows(o, p->grad.size()) = p->grad.reshaped();
        o += p->grad.size();
      }
      sum += g;
      sum2 += g.cwiseProduct(g);
    }
    const M mean = sum / draws;
    const M var = (sum2 / draws - mean.cwiseProduct(mean)).cwiseMax(0.0);
    return {mean, (var / draws).cwiseSqrt()};
  }
};

// The largest |mean| / standard error over the entries whose gradient varies at all.
double max_z(const std::pair<M, M>& s) {
  double z = 0;
  for (Index i = 0; i < s.first.size(); ++i) {
    if (s.second(i) > 1e-12) z = std::max(z, std::abs(s.first(i)) / s.second(i));
  }
  return z;
}

TEST_CASE("MDPO: at theta = theta_k the KL term's gradient is zero in expectation") {
  KlGradient at_old;
  const double z0 = max_z(at_old.stats(400));
  INFO("max |z| at theta = theta_k: " << z0);
  CHECK(z0 < 5.0);  // ~500 entries of N(0,1): the max |z| is about 3.5

  KlGradient perturbed;
  Fixture::perturb(perturbed.f.policy.parameters(), 0.3, 77);  // theta != theta_k
  const double z1 = max_z(perturbed.stats(400));
  INFO("max |z| at theta != theta_k: " << z1);
  CHECK(z1 > 15.0);
}

TEST_CASE("MDPO with c = lambda and q = 1 is SAC's actor loss on Q1") {
  Fixture f;
  MdpoCoefficients<double> k;
  k.bregman_step = 0.25;
  k.lambda_ = 0.25;
  k.policy_reg = 0;
  Tape<double> t;
  V obs = t.input(f.batch.obs);
  PolicySample<double> s = f.sample(t);
  const double mdpo =
      mdpo_policy_loss<double>(t, obs, s, f.old_policy.dist(t, obs, Grad::kFrozen), f.q1, k).item();
  const double sac = sac_actor_loss<double>(t, obs, s, f.q1, f.q1, 0.25).item();
  CHECK(mdpo == doctest::Approx(sac).epsilon(1e-14));
  // With the regularizer the difference is exactly 1e-3 (mean mu^2 + mean log_std^2).
  k.policy_reg = 1e-3;
  const double reg = 1e-3 * (s.dist.mu.value().array().square().mean() +
                             s.dist.log_std.value().array().square().mean());
  CHECK(mdpo_policy_loss<double>(t, obs, s, f.old_policy.dist(t, obs, Grad::kFrozen), f.q1, k)
            .item() == doctest::Approx(sac + reg).epsilon(1e-14));
}

// One Adam step of lambda = exp(log_lambda) for a policy with log_std fixed at `log_std`.
double lambda_after_step(double log_std, CoefLossForm form) {
  Fixture f;
  nn::ParameterSet<double> ps = f.policy.parameters();
  ps[4].value.setZero();  // log_std head: constant output
  ps[5].value.setConstant(log_std);
  ad::Param<double> log_lambda("log_lambda", 1, 1);
  nn::Adam<double> adam({&log_lambda}, {.lr = 0.01});
  Tape<double> t;
  PolicySample<double> s = f.sample(t);
  t.backward(entropy_coef_loss<double>(t, log_lambda, s.log_prob, -kAct, form));
  adam.step();
  return std::exp(log_lambda.value(0));
}

TEST_CASE("L(lambda): lambda grows when the entropy is below the target and shrinks above") {
  for (CoefLossForm form : {CoefLossForm::kLog, CoefLossForm::kDirect}) {
    // sigma = e^-4 per dimension: entropy ~ 2 (-4 + 1.42) << H = -2, so lambda must grow.
    CHECK(lambda_after_step(-4.0, form) > 1.0);
    // sigma = e^0.5: entropy above -2, so lambda must shrink.
    CHECK(lambda_after_step(0.5, form) < 1.0);
  }
}

TEST_CASE("SAC critic loss: at terminal states the target is the reward alone") {
  Fixture f;
  f.batch.terminated.setOnes();
  Tape<double> t;
  const double loss =
      sac_critic_loss<double>(t, f.batch, f.policy, {f.q1, f.q2, f.q1_target, f.q2_target}, 0.3,
                              0.99, f.eps_next)
          .item();
  V obs = t.input(f.batch.obs), act = t.input(f.batch.actions);
  const M q1 = q_value(t, f.q1, obs, act).value(), q2 = q_value(t, f.q2, obs, act).value();
  const double want = 0.5 * ((q1 - f.batch.rewards).array().square().mean() +
                             (q2 - f.batch.rewards).array().square().mean());
  CHECK(loss == doctest::Approx(want).epsilon(1e-14));
}

TEST_CASE("MDPO critic loss: the Q target bootstraps through V_target unless terminal") {
  Fixture f;
  f.batch.terminated.setZero();
  const double gamma = 0.9, lambda = 0.2;
  Tape<double> t;
  PolicySample<double> s = f.sample(t);
  MdpoCoefficients<double> k;
  k.lambda_ = lambda;
  const double loss =
      mdpo_critic_loss<double>(t, f.batch, s, {f.q1, f.q2, f.v, f.v_target}, k, gamma).item();
  V obs = t.input(f.batch.obs), act = t.input(f.batch.actions);
  const M y = f.batch.rewards + gamma * f.v_target(t, t.input(f.batch.next_obs)).value();
  const M a = s.action.value();
  const M min_q =
      q_value(t, f.q1, obs, t.input(a)).value().cwiseMin(q_value(t, f.q2, obs, t.input(a)).value());
  const M yv = min_q - lambda * s.log_prob.value();
  const double want = 0.5 * ((q_value(t, f.q1, obs, act).value() - y).array().square().mean() +
                             (q_value(t, f.q2, obs, act).value() - y).array().square().mean() +
                             (f.v(t, obs).value() - yv).array().square().mean());
  CHECK(loss == doctest::Approx(want).epsilon(1e-14));
}

// The update hands the policy loss's Q1(s, a~) (or, with --policy-q min, its min(Q1, Q2)(s, a~))
// to the critic loss, whose V target then runs Q2 alone (or no critic): the same losses and
// gradients as the V target running both critics, and no gradient from J_V reaches the policy
// through the shared node. Equal up to summation order: Q1 alone and Q1 as half of a pair may be
// summed differently (Eigen blocks a column block of a wider output its own way; at Walker2d's
// sizes in float, libxsmm's kernels give the same bits, and training runs are bit-identical).
TEST_CASE("MDPO critic loss: reusing the policy loss's Q(s, a~) changes nothing") {
  auto run = [](bool share, bool min_q) {
    Fixture f;
    Tape<double> t;
    V obs = t.input(f.batch.obs);
    PolicySample<double> s = f.sample(t);
    PolicyDist<double> old = f.old_policy.dist(t, obs, Grad::kFrozen);
    MdpoCoefficients<double> k;
    k.lambda_ = 0.2;
    V q_at_sample;
    V policy_loss = mdpo_policy_loss<double>(
        t, obs, s, old, f.q1, k, share ? &q_at_sample : nullptr, min_q ? &f.q2 : nullptr);
    MdpoCritics<double> c{f.q1, f.q2, f.v, f.v_target};
    (min_q ? c.min_q_at_sample : c.q1_at_sample) = q_at_sample;
    V critic_loss = mdpo_critic_loss<double>(t, f.batch, s, c, k, 0.9);
    std::vector<M> out = {M::Constant(1, 1, policy_loss.item()),
                          M::Constant(1, 1, critic_loss.item())};
    t.backward(policy_loss);
    for (const auto* p : f.policy.parameters()) out.push_back(p->grad);
    for (auto* net : {&f.q1, &f.q2, &f.v}) net->parameters().zero_grad();
    f.policy.parameters().zero_grad();
    t.backward(critic_loss);
    for (auto* net : {&f.q1, &f.q2, &f.v}) {
      for (const auto* p : net->parameters()) out.push_back(p->grad);
    }
    for (const auto* p : f.policy.parameters()) CHECK(p->grad.isZero(0.0));  // none from J_V
    return out;
  };
  for (bool min_q : {false, true}) {
    INFO("--policy-q " << (min_q ? "min" : "q1"));
    const std::vector<M> both = run(false, min_q), shared = run(true, min_q);
    REQUIRE(both.size() == shared.size());
    for (std::size_t i = 0; i < both.size(); ++i) {
      CHECK((both[i] - shared[i]).cwiseAbs().maxCoeff() <=
            1e-13 * (1 + both[i].cwiseAbs().maxCoeff()));
    }
  }
}

// MDPO-Tsallis's V target (the preset's lambda 0.2, q 2, float) on a fixed batch, for a policy of
// config c whose heads output mu and the raw log_std at every state, with one draw eps 0.145.
Matrix<float> tsallis_v_target(const PolicyConfig& c, float mu, float raw_log_std) {
  using F = float;
  nn::Rng rng(5);
  TanhGaussianPolicy<F> p(c, rng);
  nn::ParameterSet<F> ps = p.parameters();
  ps[2].value.setZero();  // mu head weight: the mean is its bias at every state
  ps[3].value.setConstant(mu);
  ps[4].value.setZero();  // log_std head weight
  ps[5].value.setConstant(raw_log_std);
  nn::MLP<F> q1{{kObs + kAct, 8, 1}, "q1", rng}, q2{{kObs + kAct, 8, 1}, "q2", rng};
  nn::MLP<F> v{{kObs, 8, 1}, "v", rng}, v_targ{{kObs, 8, 1}, "v_target", rng};
  Batch<F> b;
  b.obs = ad::random_matrix(kBatch, kObs, 1).cast<F>();
  b.actions = ad::random_matrix(kBatch, kAct, 2, -0.9, 0.9).cast<F>();
  b.rewards = ad::random_matrix(kBatch, 1, 3).cast<F>();
  b.next_obs = ad::random_matrix(kBatch, kObs, 4).cast<F>();
  b.terminated = Matrix<F>::Zero(kBatch, 1);
  Tape<F> t;
  PolicySample<F> s =
      p.sample(t, t.input(b.obs), t.input(Matrix<F>::Constant(kBatch, kAct, 0.145f)));
  MdpoCoefficients<F> k;
  k.tsallis_q = k.old_term_scale = 2;
  CriticParts<F> parts;
  mdpo_critic_loss<F>(t, b, s, {q1, q2, v, v_targ}, k, F(0.99), &parts);
  return parts.v_target.value();
}

// Issue 31's failing case in the training type: a batch whose policy means saturate, as the
// paper sweep's MDPO-Tsallis seed 0 had at 768,030 (mu -10.54) and past it (-12.26 at 818,572,
// then non-finite at 820,173). At q = 2 the V target's lambda l_2 grows as cosh^2 u ~ e^(2|mu|)
// and in float turns infinite at |mu| ~ 44; with --mean-bound 9 it is the value at mu = -9 for
// every mean beyond, and inside the bound the loss is the paper's, bit for bit.
TEST_CASE("MDPO-Tsallis V target: a saturated mean explodes it, --mean-bound 9 bounds it") {
  using F = float;
  auto v_target = [](F mu, double bound) {
    return tsallis_v_target(PolicyConfig{kObs, kAct, {4}, LogStdBound::kClamp, 0, bound}, mu,
                            std::log(F(0.92)));
  };
  const Matrix<F> at_9 = v_target(-9, 0);
  MESSAGE("V target at mu -9: " << at_9(0) << "; unbounded at -10.54: " << v_target(-10.54f, 0)(0)
                                << ", at -20: " << v_target(-20, 0)(0));
  CHECK(at_9.allFinite());
  CHECK(at_9.cwiseAbs().maxCoeff() < 1e7);  // 2 dimensions of l_2 ~ 5.4e6, times lambda 0.2
  CHECK(v_target(-10.54f, 0).cwiseAbs().minCoeff() > 1e7);  // 1.17e8 per dimension
  CHECK(v_target(-20, 0).cwiseAbs().minCoeff() > 1e15);
  CHECK_FALSE(v_target(-50, 0).allFinite());  // e^100 > float's 3.4e38: the divergence
  for (F mu : {-10.54f, -20.f, -50.f, -1e4f}) CHECK(v_target(mu, 9) == at_9);
  CHECK(v_target(-3, 9) == v_target(-3, 0));  // inside the bound: the paper's target
  CHECK(v_target(-3, 9) != at_9);
}

// The other end (issue 31, the benchmark's Humanoid-v4 seed 0): with |mu| <= 3 and log sigma <= 0
// the q = 2 term still grows as 1/sigma as sigma -> 0, and its first updates sat at log sigma -20,
// the clamp's floor (a single critic loss of 2.8e17), and -14.6 at 33k (4.4e11). A draw near the
// mean has density ~ 1/(sigma sqrt(2 pi)) per dimension: 1.9e8 at e^-20, 59 at e^-5. With
// --log-std-min -5 the V target is the value at -5 for every log sigma below, the paper's inside.
TEST_CASE("MDPO-Tsallis V target: a tiny sigma explodes it, --log-std-min -5 bounds it") {
  using F = float;
  auto v_target = [](F raw_log_std, double bottom) {
    return tsallis_v_target(PolicyConfig{kObs, kAct, {4}, LogStdBound::kClamp, 0, 3, 0, bottom},
                            0.5f, raw_log_std);
  };
  const Matrix<F> at_5 = v_target(-5, -20);
  MESSAGE("V target at log sigma -5: " << at_5(0) << "; at -14.6: " << v_target(-14.6f, -20)(0)
                                       << ", at -20: " << v_target(-20, -20)(0));
  CHECK(at_5.allFinite());
  CHECK(at_5.cwiseAbs().maxCoeff() < 1e2);  // 2 dimensions of l_2 below 1e2, times lambda 0.2
  CHECK(v_target(-14.6f, -20).cwiseAbs().minCoeff() > 1e5);
  CHECK(v_target(-20, -20).cwiseAbs().minCoeff() > 1e7);  // ~1.9e8 per dimension, times 0.2
  for (F raw : {-5.f, -14.6f, -20.f, -100.f}) CHECK(v_target(raw, -5) == at_5);
  CHECK(v_target(-2, -5) == v_target(-2, -20));  // inside the floor: the paper's target
  CHECK(v_target(-2, -5) != at_5);
}

}  // namespace
}  // namespace mdpo::rl::test
