// The losses of SAC, MDPO and MDPO-Auto. Each is a function of the networks, a batch and fixed
// noise eps (through the policy samples it is given), so that each can be gradient-checked.
// Per-sample quantities are B x 1 everywhere: nothing broadcasts to B x B.
//
// References: SAC = Haarnoja et al. 2018b, "Soft Actor-Critic Algorithms and Applications";
// MDPO = Tomar et al., "Mirror Descent Policy Optimization", off-policy soft form as in its
// released code; MDPO-Auto = Li, "MDPO-Auto" (the seed report), Eq. 8.
#pragma once

#include "rl/policy.hpp"
#include "rl/replay_buffer.hpp"

namespace mdpo::rl {

// Q(s, a) of a critic over concat(s, a): B x 1.
template <class T>
Var<T> q_value(Tape<T>& t, nn::MLP<T>& q, Var<T> obs, Var<T> act, Grad grad = Grad::kTrain);
// [Q1(s, a) Q2(s, a)]: B x 2, the twin critics as one graph (nn::forward_pair).
template <class T>
Var<T> q_values(Tape<T>& t, nn::MLP<T>& q1, nn::MLP<T>& q2, Var<T> obs, Var<T> act,
                Grad grad = Grad::kTrain);

// The nodes of a critic loss that say how a step went (the trainer's diagnostics, issue 31):
// filled when a loss is given a pointer to them; null nodes are absent.
template <class T>
struct CriticParts {
  Var<T> q;         // [Q1 Q2](s, a) at the batch: B x 2
  Var<T> target;    // the Q target y: B x 1
  Var<T> v;         // MDPO: V(s), B x 1
  Var<T> v_target;  // MDPO: the V target, B x 1
  Var<T> log_term;  // the target's per-sample log term: log pi(a'|s') (SAC), l_q(a~|s) (MDPO)
};

// ---- SAC ----

template <class T>
struct SacCritics {
  nn::MLP<T>& q1;
  nn::MLP<T>& q2;
  nn::MLP<T>& q1_target;
  nn::MLP<T>& q2_target;
};

// 0.5 (MSE(Q1(s,a), y) + MSE(Q2(s,a), y)),
//   y = r + gamma (1 - d) (min_j Qtarg_j(s', a') - alpha log pi(a'|s')), no gradient through y,
// with a' = the policy's sample at s' under eps_next (B x A).
template <class T>
Var<T> sac_critic_loss(Tape<T>& t, const Batch<T>& batch, TanhGaussianPolicy<T>& policy,
                       SacCritics<T> critics, T alpha, T gamma, const Matrix<T>& eps_next,
                       CriticParts<T>* parts = nullptr);

// mean(alpha log pi(a~|s) - min(Q1, Q2)(s, a~)) for the sample a~ at obs; the critics are
// used frozen (their gradients are the critic loss's business).
template <class T>
Var<T> sac_actor_loss(Tape<T>& t, Var<T> obs, const PolicySample<T>& sample, nn::MLP<T>& q1,
                      nn::MLP<T>& q2, T alpha);

// ---- The entropy coefficient: SAC's alpha and MDPO-Auto's lambda ----

enum class CoefLossForm {
  kLog,     // -mean(log c * stopgrad(log pi + H)): SB3, SB2, MDPO-Auto's code (default)
  kDirect,  // -mean(c * stopgrad(log pi + H)), c = exp(log c): the papers' form, CleanRL
};

// The loss of a coefficient c = exp(log_coef) with target entropy H (= -dim A), log_prob B x 1.
// Its gradient makes c grow when the entropy -E[log pi] is below H and shrink above it.
template <class T>
Var<T> entropy_coef_loss(Tape<T>& t, ad::Param<T>& log_coef, Var<T> log_prob, T target_entropy,
                         CoefLossForm form = CoefLossForm::kLog);

// ---- MDPO ----

// How MDPO's l_q reads the per-dimension log-densities l_i. The released MDPO code builds every
// l_q, at any q, as a q-logarithm of max(exp(l_i), 1e-6): a dimension's density is floored at
// 1e-6 and has no gradient below it. That bounds the old-policy term q (lambda - c) l_q(a~|s;
// theta_k), which otherwise grows as ((u - mu_k) / sigma_k)^2: measured in the paper sweep's
// MDPO-Auto (m = 1000) runs, where sigma_k fell to e^-10 in one dimension, 1e6-1e14 policy
// losses whose gradients filled Adam's second moments, and once lambda > c a loss with no
// minimum (issue 12). The released MDPO-Auto code switched to plain log-probabilities, harmless
// there because its m = 1 keeps pi_k = pi.
enum class LogType {
  kQLog,  // the q-logarithm of each dimension's density floored at 1e-6 (MDPO's code; default)
  kLog,   // the plain log-density, no floor: q = 1 only (MDPO-Auto's code, log_type = "log")
};

// How MDPO-Tsallis at q = 2 estimates its l_2 terms (the policy loss's two, the V target's):
enum class TsallisEstimator {
  kSample,  // at the policy's one draw a~, as the paper and the released code do (default)
  kExact,   // their expectations over a~ in closed form, rl/expected_l2.hpp (q = 2 only)
};

// The q-logarithm of the density, per action dimension, summed: B x 1.
//   kQLog, q = 1:  sum_i max(l_i, log 1e-6)
//   kQLog, q != 1: sum_i (exp((q - 1) max(l_i, log 1e-6)) - 1) / (q - 1)
//   kLog (q = 1):  sum_i l_i
// with l_i the per-dimension log-densities (B x A), computed in log space.
template <class T>
Var<T> q_log(Var<T> log_prob_dims, T tsallis_q, LogType type = LogType::kQLog);

template <class T>
struct MdpoCoefficients {
  T bregman_step = T(0.4);  // c = 1/t_k
  T lambda_ = T(0.2);       // entropy coefficient
  T tsallis_q = T(1);       // q of the q-logarithm (1: KL / Shannon)
  T old_term_scale = T(1);  // the factor q on the old-policy term (= tsallis_q, except presets)
  // c_k = max(c, lambda), i.e. t_k lambda <= 1: the step size under which the linearized
  // mirror-descent step contracts (examples/results/auto_step_bound). false: c_k = c.
  bool step_at_least_lambda = false;
  T policy_reg = T(1e-3);  // weight of mean(mu^2) and of mean(log_std^2)
  LogType log_type = LogType::kQLog;
  TsallisEstimator estimator = TsallisEstimator::kSample;
};

// The Bregman coefficient c_k = 1/t_k of this update: c, or max(c, lambda) under
// step_at_least_lambda. Solved exactly, the policy loss below gives log pi_{k+1} =
// (1 - lambda/c_k) log pi_k + Q/c_k + const: its error contracts only for lambda < 2 c_k, and
// without sign changes for lambda <= c_k, the step condition of entropy-regularized natural
// policy gradient (Cen et al. 2021, eta tau <= 1 - gamma).
template <class T>
T bregman_coefficient(const MdpoCoefficients<T>& k);

// The critic MDPO's policy loss maximizes (--policy-q).
enum class PolicyQ {
  kQ1,   // Q1(s, a~) alone: the released MDPO and MDPO-Auto code's (default)
  kMin,  // min(Q1, Q2)(s, a~): SAC's actor's, the clipped double Q of Fujimoto et al. 2018
};

// J_pi = mean[c l_q(a~|s; theta) + q (lambda - c) l_q(a~|s; theta_k) - Q1(s, a~)]
//        + reg mean(mu^2) + reg mean(log_std^2), c = bregman_coefficient(k),
// a~ the current policy's sample, `old` the old policy pi_k's Gaussian at the same states
// (frozen: no gradient into theta_k; gradients reach theta through u). Given q2 (PolicyQ::kMin),
// min(Q1, Q2)(s, a~) takes Q1's place. The critics are used frozen; the node of their value at
// a~ goes to *q_at_sample if given (the critic loss can reuse it, below).
template <class T>
Var<T> mdpo_policy_loss(Tape<T>& t, Var<T> obs, const PolicySample<T>& sample,
                        const PolicyDist<T>& old, nn::MLP<T>& q1, const MdpoCoefficients<T>& k,
                        Var<T>* q_at_sample = nullptr, nn::MLP<T>* q2 = nullptr);

template <class T>
struct MdpoCritics {
  nn::MLP<T>& q1;
  nn::MLP<T>& q2;
  nn::MLP<T>& v;
  nn::MLP<T>& v_target;
  // The critics the V target reads; null means q1 and q2 themselves (training). A gradient test
  // passes frozen copies, so that finite differences hold the stop-gradient target fixed.
  nn::MLP<T>* v_target_q1 = nullptr;
  nn::MLP<T>* v_target_q2 = nullptr;
  // Q1(s, a~) as the policy loss computed it (mdpo_policy_loss's q1_at_sample, the same network,
  // weights and inputs): the V target then runs Q2 alone beside it, one forward of Q1 fewer,
  // the same values up to summation order (bit for bit in float at Walker2d's sizes). Unset (or
  // with v_target_q1), it runs both.
  Var<T> q1_at_sample{};
  // min(Q1, Q2)(s, a~) as the policy loss computed it (PolicyQ::kMin): the V target's min_q
  // itself, no critic forward at all. Ignored with v_target_q1.
  Var<T> min_q_at_sample{};
};

// J_Q1 + J_Q2 + J_V, trained by one optimizer:
//   J_Qj = 0.5 mean(Qj(s, a) - stopgrad[r + gamma (1 - d) V_target(s')])^2
//   J_V  = 0.5 mean(V(s) - stopgrad[min(Q1, Q2)(s, a~) - lambda l_q(a~|s; theta)])^2
// with lambda, q and the log type from k.
template <class T>
Var<T> mdpo_critic_loss(Tape<T>& t, const Batch<T>& batch, const PolicySample<T>& sample,
                        MdpoCritics<T> critics, const MdpoCoefficients<T>& k, T gamma,
                        CriticParts<T>* parts = nullptr);

}  // namespace mdpo::rl
