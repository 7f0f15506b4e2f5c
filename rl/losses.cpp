#include "rl/losses.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rl/expected_l2.hpp"

namespace mdpo::rl {

using ad::stop_gradient;

namespace {

template <class T>
void check_batch(const Batch<T>& b) {
  const Index n = b.size();
  if (b.actions.rows() != n || b.rewards.rows() != n || b.next_obs.rows() != n ||
      b.terminated.rows() != n || b.rewards.cols() != 1 || b.terminated.cols() != 1) {
    throw std::invalid_argument(
        "batch: obs, actions, rewards (B x 1), next_obs and terminated "
        "(B x 1) must have the same number of rows");
  }
}

// sum_j 0.5 mean_i((x_ij - target_i)^2) with target B x 1 and no gradient through it: one
// critic's J for x B x 1, both twin critics' J_Q1 + J_Q2 at once for x = [Q1 Q2].
template <class T>
Var<T> half_mse(Var<T> x, Var<T> target) {
  return ad::mean(ad::square(x - stop_gradient(target))) * T(0.5 * static_cast<double>(x.cols()));
}

// min(Q1, Q2) of a B x 2 pair.
template <class T>
Var<T> min_pair(Var<T> q) {
  return ad::minimum(ad::slice_cols(q, 0, 1), ad::slice_cols(q, 1, 1));
}

// Whether the l_q terms are l_2's closed-form expectations, which hold at q = 2 with the exact
// squash term only (the q-log of the released code, without its floor).
template <class T>
bool exact_l2(const MdpoCoefficients<T>& k, const PolicyDist<T>& pi) {
  if (k.estimator == TsallisEstimator::kSample) return false;
  if (k.tsallis_q != T(2) || k.log_type != LogType::kQLog || pi.squash_eps != T(0)) {
    throw std::invalid_argument(
        "the exact l_2 estimator needs tsallis_q 2, the q-log and the exact squash term");
  }
  return true;
}

}  // namespace

template <class T>
Var<T> q_value(Tape<T>& t, nn::MLP<T>& q, Var<T> obs, Var<T> act, Grad grad) {
  return q(t, ad::concat_cols(obs, act), grad);
}

template <class T>
Var<T> q_values(Tape<T>& t, nn::MLP<T>& q1, nn::MLP<T>& q2, Var<T> obs, Var<T> act, Grad grad) {
  return nn::forward_pair(t, q1, q2, ad::concat_cols(obs, act), grad);
}

template <class T>
Var<T> sac_critic_loss(Tape<T>& t, const Batch<T>& batch, TanhGaussianPolicy<T>& policy,
                       SacCritics<T> c, T alpha, T gamma, const Matrix<T>& eps_next,
                       CriticParts<T>* parts) {
  check_batch(batch);
  Var<T> obs = t.input(batch.obs), act = t.input(batch.actions);
  Var<T> next_obs = t.input(batch.next_obs);
  // The target (SAC 2018b, J_Q with the soft state value of the target critics) needs no
  // gradient: frozen networks and constant inputs make every node of it gradient-free.
  PolicySample<T> next = policy.sample(t, next_obs, t.input(eps_next), Grad::kFrozen);
  Var<T> q_next =
      min_pair(q_values(t, c.q1_target, c.q2_target, next_obs, next.action, Grad::kFrozen));
  Var<T> not_done = T(1) - t.input(batch.terminated);
  // y = r + gamma (1 - d) (min Qtarg(s', a') - alpha log pi(a'|s')): the entropy term inside
  // the mask (SB3 issue #76).
  Var<T> y = t.input(batch.rewards) + gamma * not_done * (q_next - alpha * next.log_prob);
  Var<T> q = q_values(t, c.q1, c.q2, obs, act);
  if (parts) *parts = {q, y, {}, {}, next.log_prob};
  return half_mse(q, y);
}

template <class T>
Var<T> sac_actor_loss(Tape<T>& t, Var<T> obs, const PolicySample<T>& s, nn::MLP<T>& q1,
                      nn::MLP<T>& q2, T alpha) {
  Var<T> q = min_pair(q_values(t, q1, q2, obs, s.action, Grad::kFrozen));
  // J_pi = E[alpha log pi(f(eps; s)|s) - Q(s, f(eps; s))] (SAC 2018b, reparameterized).
  return ad::mean(alpha * s.log_prob - q);
}

template <class T>
Var<T> entropy_coef_loss(Tape<T>& t, ad::Param<T>& log_coef, Var<T> log_prob, T target_entropy,
                         CoefLossForm form) {
  if (log_coef.value.rows() != 1 || log_coef.value.cols() != 1) {
    throw std::invalid_argument("entropy_coef_loss: the coefficient must be 1x1");
  }
  Var<T> gap = stop_gradient(log_prob + target_entropy);  // log pi + H, B x 1
  Var<T> c = t.param(log_coef);
  if (form == CoefLossForm::kDirect) c = ad::exp(c);
  // L(c) = -mean(c stopgrad(log pi + H)): SAC 2018b J(alpha); MDPO-Auto Eq. 8 for lambda.
  return -ad::mean(c * gap);
}

template <class T>
Var<T> q_log(Var<T> log_prob_dims, T tsallis_q, LogType type) {
  if (!(tsallis_q >= T(1) && tsallis_q <= T(2))) {
    throw std::invalid_argument("q_log: tsallis_q must be in [1, 2], got " +
                                std::to_string(static_cast<double>(tsallis_q)));
  }
  if (type == LogType::kLog) {
    if (tsallis_q != T(1)) throw std::invalid_argument("q_log: the plain log needs tsallis_q 1");
    return ad::row_sum(log_prob_dims);
  }
  const T floor = T(std::log(1e-6));  // the released code's max(x, 1e-6), in log space
  Var<T> l = ad::clamp(log_prob_dims, floor, std::numeric_limits<T>::infinity());
  if (tsallis_q == T(1)) return ad::row_sum(l);  // ln_1 = log
  const T k = tsallis_q - T(1);
  // ln_q(x) = (x^(q-1) - 1) / (q - 1) with x = exp(l): per dimension, summed.
  return ad::row_sum((ad::exp(l * k) - T(1)) / k);
}

template <class T>
T bregman_coefficient(const MdpoCoefficients<T>& k) {
  return k.step_at_least_lambda ? std::max(k.bregman_step, k.lambda_) : k.bregman_step;
}

template <class T>
Var<T> mdpo_policy_loss(Tape<T>& t, Var<T> obs, const PolicySample<T>& s, const PolicyDist<T>& old,
                        nn::MLP<T>& q1, const MdpoCoefficients<T>& k, Var<T>* q_at_sample,
                        nn::MLP<T>* q2) {
  const T c = bregman_coefficient(k);  // 1/t_k
  Var<T> lq, lq_old;                   // l_q(a~|s; theta), l_q(a~|s; theta_k)
  if (exact_l2(k, s.dist)) {
    lq = expected_l2(s.dist);  // E_a~[l_2(a~|s; theta)], the same term's expectation
    lq_old = expected_l2_cross(s.dist, old);
  } else {
    lq = q_log(s.log_prob_dims, k.tsallis_q, k.log_type);
    lq_old = q_log(squashed_log_prob_dims(s.u, old), k.tsallis_q, k.log_type);
  }
  Var<T> q = q2 ? min_pair(q_values(t, q1, *q2, obs, s.action, Grad::kFrozen))
                : q_value(t, q1, obs, s.action, Grad::kFrozen);
  if (q_at_sample) *q_at_sample = q;
  // MDPO off-policy soft policy loss (Eq. 7, Q1 or min(Q1, Q2) for Q):
  //   E[c l_q(theta) + q (lambda - c) l_q(theta_k) - Q(s, a~)]
  Var<T> j = ad::mean(c * lq + (k.old_term_scale * (k.lambda_ - c)) * lq_old - q);
  if (k.policy_reg == T(0)) return j;
  // + 1e-3 mean(mu^2) + 1e-3 mean(log_std^2), the released code's regularizer.
  return j +
         k.policy_reg * (ad::mean(ad::square(s.dist.mu)) + ad::mean(ad::square(s.dist.log_std)));
}

template <class T>
Var<T> mdpo_critic_loss(Tape<T>& t, const Batch<T>& batch, const PolicySample<T>& s,
                        MdpoCritics<T> c, const MdpoCoefficients<T>& k, T gamma,
                        CriticParts<T>* parts) {
  check_batch(batch);
  Var<T> obs = t.input(batch.obs), act = t.input(batch.actions);
  // [V(s) V_target(s')] as one pair graph (V trained, V_target frozen).
  Var<T> v_pair =
      nn::forward_pair(t, c.v, c.v_target, ad::concat_cols(obs, t.input(batch.next_obs)),
                       Grad::kTrain, Grad::kFrozen);
  // Q target: r + gamma (1 - d) V_target(s'), no gradient.
  Var<T> v_next = stop_gradient(ad::slice_cols(v_pair, 1, 1));
  Var<T> y_q = t.input(batch.rewards) + gamma * (T(1) - t.input(batch.terminated)) * v_next;
  // V target: min(Q1, Q2)(s, a~) - lambda l_q(a~|s; theta), no gradient.
  Var<T> a = stop_gradient(s.action);
  nn::MLP<T>& tq1 = c.v_target_q1 ? *c.v_target_q1 : c.q1;
  nn::MLP<T>& tq2 = c.v_target_q2 ? *c.v_target_q2 : c.q2;
  const bool shared = !c.v_target_q1;
  Var<T> min_q =
      shared && c.min_q_at_sample.id() >= 0 ? stop_gradient(c.min_q_at_sample)
      : shared && c.q1_at_sample.id() >= 0
          ? ad::minimum(stop_gradient(c.q1_at_sample), q_value(t, tq2, obs, a, Grad::kFrozen))
          : min_pair(q_values(t, tq1, tq2, obs, a, Grad::kFrozen));
  Var<T> lq = stop_gradient(exact_l2(k, s.dist) ? expected_l2(s.dist)
                                                : q_log(s.log_prob_dims, k.tsallis_q, k.log_type));
  Var<T> y_v = min_q - k.lambda_ * lq;
  Var<T> q = q_values(t, c.q1, c.q2, obs, act), v = ad::slice_cols(v_pair, 0, 1);
  if (parts) *parts = {q, y_q, v, y_v, lq};
  return half_mse(q, y_q) + half_mse(v, y_v);
}

#define MDPO_INSTANTIATE(T)                                                                        \
  template Var<T> q_value(Tape<T>&, nn::MLP<T>&, Var<T>, Var<T>, Grad);                            \
  template Var<T> q_values(Tape<T>&, nn::MLP<T>&, nn::MLP<T>&, Var<T>, Var<T>, Grad);              \
  template Var<T> sac_critic_loss(Tape<T>&, const Batch<T>&, TanhGaussianPolicy<T>&,               \
                                  SacCritics<T>, T, T, const Matrix<T>&, CriticParts<T>*);         \
  template Var<T> sac_actor_loss(Tape<T>&, Var<T>, const PolicySample<T>&, nn::MLP<T>&,            \
                                 nn::MLP<T>&, T);                                                  \
  template Var<T> entropy_coef_loss(Tape<T>&, ad::Param<T>&, Var<T>, T, CoefLossForm);             \
  template Var<T> q_log(Var<T>, T, LogType);                                                       \
  template T bregman_coefficient(const MdpoCoefficients<T>&);                                      \
  template Var<T> mdpo_policy_loss(Tape<T>&, Var<T>, const PolicySample<T>&, const PolicyDist<T>&, \
                                   nn::MLP<T>&, const MdpoCoefficients<T>&, Var<T>*, nn::MLP<T>*); \
  template Var<T> mdpo_critic_loss(Tape<T>&, const Batch<T>&, const PolicySample<T>&,              \
                                   MdpoCritics<T>, const MdpoCoefficients<T>&, T,                  \
                                   CriticParts<T>*);
MDPO_INSTANTIATE(float)
MDPO_INSTANTIATE(double)

}  // namespace mdpo::rl
