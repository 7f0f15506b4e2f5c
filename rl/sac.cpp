// SAC with automatic temperature (Haarnoja et al. 2018b), in SB3's update order:
//   1. sample a~ ~ pi(.|s) (reparameterized, noise eps)
//   2. alpha step on the sample, L(alpha) = -mean(log alpha (log pi(a~|s) + H)); the rest of
//      the step uses alpha from before it
//   3. critic step on 0.5 sum_j MSE(Q_j(s,a), y), y from the target critics at s'
//   4. actor step on mean(alpha log pi(a~|s) - min_j Q_j(s, a~)) with the updated critics
//   5. Polyak update of the target critics
#include <cmath>

#include "rl/algorithms.hpp"

namespace mdpo::rl {

namespace {

using nn::MLP;

class Sac final : public Agent {
 public:
  Sac(const AgentConfig& c, std::uint64_t seed)
      : c_(c),
        init_(nn::Rng::stream(seed, "init")),
        policy_(PolicyConfig{c.obs_dim, c.act_dim, c.hidden, c.log_std_bound, c.squash_eps,
                             c.mean_bound, c.log_std_max, c.log_std_min},
                init_),
        q1_(critic_sizes(c), "q1", init_),
        q2_(critic_sizes(c), "q2", init_),
        q1_target_(q1_),
        q2_target_(q2_),
        log_alpha_("log_alpha", 1, 1),
        actor_opt_(policy_.parameters(), {.lr = c.policy_lr}),
        critic_opt_(critic_params(), {.lr = c.q_lr}),
        alpha_opt_({&log_alpha_}, {.lr = c.coef_lr}),
        target_entropy_(-static_cast<float>(c.act_dim)) {
    log_alpha_.value(0) = static_cast<float>(std::log(c.coef_init));
    targets_ = q1_target_.parameters();
    targets_.append(q2_target_.parameters());
  }

  const char* coef_name() const override { return "alpha"; }
  TanhGaussianPolicy<float>& policy() override { return policy_; }

  void act(const Matrix<float>& obs, const Matrix<float>& eps, bool deterministic,
           Matrix<float>& action) override {
    policy_action(policy_, act_tape_, obs, eps, deterministic, action);
  }

  UpdateMetrics update(const Batch<float>& b, const Matrix<float>& eps,
                       const Matrix<float>& eps_next) override {
    Tape<float>& t = tape_;
    t.reset();
    UpdateMetrics m;
    Var<float> obs = t.input(b.obs);
    PolicySample<float> s = policy_.sample(t, obs, t.input(eps));  // 1.
    const float alpha = std::exp(log_alpha_.value(0));             // before the alpha step
    if (c_.auto_coef) {                                            // 2.
      Var<float> alpha_loss =
          entropy_coef_loss(t, log_alpha_, s.log_prob, target_entropy_, c_.coef_loss_form);
      alpha_opt_.zero_grad();
      t.backward(alpha_loss);
      alpha_opt_.step();
      m.coef_loss = alpha_loss.item();
    }
    CriticParts<float> parts;
    Var<float> critic_loss =  // 3.
        sac_critic_loss(t, b, policy_, {q1_, q2_, q1_target_, q2_target_}, alpha,
                        static_cast<float>(c_.gamma), eps_next, &parts);
    diagnose(m.d, s, parts, critic_loss);
    if (probe) write_probe(*probe, b, s, parts);
    critic_opt_.zero_grad();
    t.backward(critic_loss);
    m.d.critic_grad_norm = critics_.grad_norm();
    critic_opt_.step();
    Var<float> actor_loss = sac_actor_loss(t, obs, s, q1_, q2_, alpha);  // 4.
    actor_opt_.zero_grad();
    t.backward(actor_loss);
    m.d.actor_grad_norm = policy_params_.grad_norm();
    actor_opt_.step();
    targets_.polyak_update(critics_, static_cast<float>(c_.tau));  // 5.
    m.actor_loss = actor_loss.item();
    m.critic_loss = critic_loss.item();
    m.coef = alpha;
    m.entropy = -s.log_prob.value().mean();
    return m;
  }

  void save(nn::TensorArchive& a) const override {
    nn::save_parameters(a, "", policy_.parameters());
    nn::save_parameters(a, "", q1_.parameters());  // the critics, as critic_params() lists them
    nn::save_parameters(a, "", q2_.parameters());
    nn::save_parameters(a, "target.", q1_target_.parameters());
    nn::save_parameters(a, "target.", q2_target_.parameters());
    a.put("log_alpha", log_alpha_.value);
    actor_opt_.save(a, "actor_opt");
    critic_opt_.save(a, "critic_opt");
    alpha_opt_.save(a, "alpha_opt");
  }

  void load(const nn::TensorArchive& a) override {
    a.check_finite<float>("log_alpha", 1, 1);
    // Every check first (load_parameters and Adam::load check before they assign), so a bad
    // file fails before the first assignment.
    nn::load_parameters(a, "", policy_.parameters());
    nn::load_parameters(a, "", critic_params());
    nn::load_parameters(a, "target.", q1_target_.parameters());
    nn::load_parameters(a, "target.", q2_target_.parameters());
    a.get("log_alpha", log_alpha_.value);
    actor_opt_.load(a, "actor_opt");
    critic_opt_.load(a, "critic_opt");
    alpha_opt_.load(a, "alpha_opt");
  }

 private:
  static std::vector<Index> critic_sizes(const AgentConfig& c) {
    std::vector<Index> s = {c.obs_dim + c.act_dim};
    s.insert(s.end(), c.hidden.begin(), c.hidden.end());
    s.push_back(1);
    return s;
  }
  nn::ParameterSet<float> critic_params() {
    nn::ParameterSet<float> p = q1_.parameters();
    p.append(q2_.parameters());
    return p;
  }

  AgentConfig c_;
  nn::Rng init_;
  TanhGaussianPolicy<float> policy_;
  MLP<float> q1_, q2_, q1_target_, q2_target_;
  ad::Param<float> log_alpha_;
  nn::Adam<float> actor_opt_, critic_opt_, alpha_opt_;
  // Lists built once: a gradient step allocates nothing.
  nn::ParameterSet<float> critics_ = critic_params(), targets_;
  nn::ParameterSet<float> policy_params_ = policy_.parameters();
  float target_entropy_;
  Tape<float> tape_, act_tape_;
};

}  // namespace

std::unique_ptr<Agent> make_sac(const AgentConfig& config, std::uint64_t seed) {
  return std::make_unique<Sac>(config, seed);
}

}  // namespace mdpo::rl
