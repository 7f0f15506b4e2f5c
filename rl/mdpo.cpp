// Off-policy soft MDPO (Tomar et al.) and MDPO-Auto (Li, the seed report), one gradient step:
//   1. sample a~ = tanh(mu + sigma eps) at s; pi_k's Gaussian at s (frozen)
//   2. from this one forward pass: J_pi (c l_q(theta) + q (lambda - c) l_q(theta_k) - Q1, or
//      min(Q1, Q2) with --policy-q min) and
//      J_Q1 + J_Q2 + J_V (V target min(Q1,Q2)(s,a~) - lambda l_q(a~|s;theta))
//   3. policy step, then value step (one Adam over Q1, Q2 and V)
//   4. MDPO-Auto: lambda step on L(lambda) = -mean(log lambda (log pi(a~|s) + H)) (Eq. 8),
//      on the pre-update sample; the step used lambda from before it
//   5. Polyak update of V_target; every m gradient steps pi_k <- pi
#include <cmath>

#include "rl/algorithms.hpp"

namespace mdpo::rl {

namespace {

using nn::MLP;

class Mdpo final : public Agent {
 public:
  Mdpo(const AgentConfig& c, std::uint64_t seed)
      : c_(c),
        init_(nn::Rng::stream(seed, "init")),
        policy_(PolicyConfig{c.obs_dim, c.act_dim, c.hidden, c.log_std_bound, c.squash_eps,
                             c.mean_bound, c.log_std_max, c.log_std_min},
                init_),
        old_policy_(policy_),
        q1_(sizes(c.obs_dim + c.act_dim), "q1", init_),
        q2_(sizes(c.obs_dim + c.act_dim), "q2", init_),
        v_(sizes(c.obs_dim), "v", init_),
        v_target_(v_),
        log_lambda_("log_lambda", 1, 1),
        actor_opt_(policy_.parameters(), {.lr = c.policy_lr}),
        critic_opt_(value_params(), {.lr = c.q_lr}),
        lambda_opt_({&log_lambda_}, {.lr = c.coef_lr}),
        target_entropy_(-static_cast<float>(c.act_dim)) {
    log_lambda_.value(0) = static_cast<float>(std::log(c.coef_init));
    k_.bregman_step = static_cast<float>(c.bregman_step);
    k_.step_at_least_lambda = c.step_at_least_lambda;
    k_.tsallis_q = static_cast<float>(c.tsallis_q);
    k_.old_term_scale = static_cast<float>(c.old_term_scale);
    k_.policy_reg = static_cast<float>(c.policy_reg);
    k_.log_type = c.log_type;
    k_.estimator = c.tsallis_estimator;
  }

  const char* coef_name() const override { return "lambda"; }
  TanhGaussianPolicy<float>& policy() override { return policy_; }

  void act(const Matrix<float>& obs, const Matrix<float>& eps, bool deterministic,
           Matrix<float>& action) override {
    policy_action(policy_, act_tape_, obs, eps, deterministic, action);
  }

  UpdateMetrics update(const Batch<float>& b, const Matrix<float>& eps,
                       const Matrix<float>&) override {
    Tape<float>& t = tape_;
    t.reset();
    const float lambda = std::exp(log_lambda_.value(0));
    Var<float> obs = t.input(b.obs);
    PolicyDist<float> old;  // pi_k at s, frozen, computed beside the sample (one pair graph)
    PolicySample<float> s = policy_.sample_beside(t, obs, t.input(eps), old_policy_, old);  // 1.
    k_.lambda_ = lambda;                                                                    // 2.
    const bool min_q = c_.policy_q == PolicyQ::kMin;
    Var<float> q_at_sample;  // Q1 or min(Q1, Q2) at (s, a~): the policy loss's, reused below
    Var<float> policy_loss =
        mdpo_policy_loss(t, obs, s, old, q1_, k_, &q_at_sample, min_q ? &q2_ : nullptr);
    MdpoCritics<float> critics{q1_, q2_, v_, v_target_};
    (min_q ? critics.min_q_at_sample : critics.q1_at_sample) = q_at_sample;
    CriticParts<float> parts;
    Var<float> value_loss =
        mdpo_critic_loss(t, b, s, critics, k_, static_cast<float>(c_.gamma), &parts);
    UpdateMetrics m;
    diagnose(m.d, s, parts, value_loss);
    if (probe) write_probe(*probe, b, s, parts);
    actor_opt_.zero_grad();  // 3.
    t.backward(policy_loss);
    m.d.actor_grad_norm = policy_params_.grad_norm();
    actor_opt_.step();
    critic_opt_.zero_grad();
    t.backward(value_loss);
    m.d.critic_grad_norm = value_params_.grad_norm();
    critic_opt_.step();
    if (c_.auto_coef) {  // 4.
      Var<float> lambda_loss =
          entropy_coef_loss(t, log_lambda_, s.log_prob, target_entropy_, c_.coef_loss_form);
      lambda_opt_.zero_grad();
      t.backward(lambda_loss);
      lambda_opt_.step();
      m.coef_loss = lambda_loss.item();
    }
    v_target_params_.polyak_update(v_params_, static_cast<float>(c_.tau));  // 5.
    if (++grad_steps_ % c_.old_policy_interval == 0) old_params_.assign(policy_params_);
    m.actor_loss = policy_loss.item();
    m.critic_loss = value_loss.item();
    m.coef = lambda;
    m.entropy = -s.log_prob.value().mean();
    return m;
  }

  void save(nn::TensorArchive& a) const override {
    nn::save_parameters(a, "", policy_.parameters());
    nn::save_parameters(a, "old.", old_policy_.parameters());
    for (const nn::MLP<float>* net : {&q1_, &q2_, &v_}) {  // as value_params() lists them
      nn::save_parameters(a, "", net->parameters());
    }
    nn::save_parameters(a, "target.", v_target_.parameters());
    a.put("log_lambda", log_lambda_.value);
    a.put_int("mdpo.grad_steps", grad_steps_);
    actor_opt_.save(a, "actor_opt");
    critic_opt_.save(a, "critic_opt");
    lambda_opt_.save(a, "lambda_opt");
  }

  void load(const nn::TensorArchive& a) override {
    a.check_finite<float>("log_lambda", 1, 1);
    nn::load_parameters(a, "", policy_.parameters());
    nn::load_parameters(a, "old.", old_policy_.parameters());
    nn::load_parameters(a, "", value_params());
    nn::load_parameters(a, "target.", v_target_.parameters());
    a.get("log_lambda", log_lambda_.value);
    grad_steps_ = a.get_int("mdpo.grad_steps");
    if (grad_steps_ < 0 || grad_steps_ > 1'000'000'000'000) {
      throw nn::FormatError("checkpoint: mdpo.grad_steps out of range");
    }
    actor_opt_.load(a, "actor_opt");
    critic_opt_.load(a, "critic_opt");
    lambda_opt_.load(a, "lambda_opt");
  }

 private:
  std::vector<Index> sizes(Index in) const {
    std::vector<Index> s = {in};
    s.insert(s.end(), c_.hidden.begin(), c_.hidden.end());
    s.push_back(1);
    return s;
  }
  nn::ParameterSet<float> value_params() {
    nn::ParameterSet<float> p = q1_.parameters();
    p.append(q2_.parameters());
    p.append(v_.parameters());
    return p;
  }

  AgentConfig c_;
  nn::Rng init_;
  TanhGaussianPolicy<float> policy_, old_policy_;
  MLP<float> q1_, q2_, v_, v_target_;
  ad::Param<float> log_lambda_;
  nn::Adam<float> actor_opt_, critic_opt_, lambda_opt_;
  // Lists built once: a gradient step allocates nothing.
  nn::ParameterSet<float> policy_params_ = policy_.parameters(),
                          old_params_ = old_policy_.parameters();
  nn::ParameterSet<float> v_params_ = v_.parameters(), v_target_params_ = v_target_.parameters();
  nn::ParameterSet<float> value_params_ = value_params();
  float target_entropy_;
  MdpoCoefficients<float>
      k_;  // c, q, the old-term factor, the regularizer: set once; lambda per step
  std::int64_t grad_steps_ = 0;
  Tape<float> tape_, act_tape_;
};

}  // namespace

std::unique_ptr<Agent> make_mdpo(const AgentConfig& config, std::uint64_t seed) {
  return std::make_unique<Mdpo>(config, seed);
}

}  // namespace mdpo::rl
