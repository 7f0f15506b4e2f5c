// SAC (auto-alpha, SB3's update order) and off-policy soft MDPO with a fixed or learned lambda
// (MDPO-Auto): networks, optimizers and one gradient step each, reading like the papers.
#pragma once

#include <memory>
#include <vector>

#include "nn/adam.hpp"
#include "rl/agent.hpp"

namespace mdpo::rl {

struct AgentConfig {
  Index obs_dim = 0, act_dim = 0;
  std::vector<Index> hidden = {256, 256};
  LogStdBound log_std_bound = LogStdBound::kClamp;
  double squash_eps = 0;                 // log pi's squash term (PolicyConfig)
  double mean_bound = 0;                 // the pre-squash mean's clamp (PolicyConfig); 0: none
  double log_std_max = 2;                // the top of log sigma's range (PolicyConfig)
  double log_std_min = kClampLogStdMin;  // the bottom of the clamped range (PolicyConfig)
  double gamma = 0.99, tau = 0.005;
  double policy_lr = 3e-4, q_lr = 3e-4, coef_lr = 3e-4;
  bool auto_coef = true;   // learn alpha / lambda
  double coef_init = 1.0;  // its initial (or fixed) value
  CoefLossForm coef_loss_form = CoefLossForm::kLog;
  // MDPO only
  double bregman_step = 0.4;          // c = 1/t_k
  bool step_at_least_lambda = false;  // c_k = max(c, lambda) (MdpoCoefficients)
  double tsallis_q = 1.0;             // q of the q-logarithm
  double old_term_scale = 1.0;        // factor on the old-policy term (q; 2 in the released preset)
  int old_policy_interval = 1000;     // m: gradient steps between refreshes of pi_k
  double policy_reg = 1e-3;
  LogType log_type = LogType::kQLog;  // l_q's floor (plain log in the released preset)
  TsallisEstimator tsallis_estimator = TsallisEstimator::kSample;
  PolicyQ policy_q = PolicyQ::kQ1;  // the critic the policy loss maximizes
};

std::unique_ptr<Agent> make_sac(const AgentConfig& config, std::uint64_t seed);
std::unique_ptr<Agent> make_mdpo(const AgentConfig& config, std::uint64_t seed);

}  // namespace mdpo::rl
