// What the trainer needs of an algorithm: act, take one gradient step on a batch, report its
// losses and entropy coefficient, and save or load its whole state.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

#include "nn/archive.hpp"
#include "rl/losses.hpp"

namespace mdpo::rl {

// What one gradient step's own nodes say about it (issue 31: a divergence explains itself).
// Over a progress.csv window q_abs_mean is summed (a mean per update in the file), the others
// are the window's extremes.
struct UpdateDiagnostics {
  double q_abs_mean = 0;        // mean |Q_j(s, a)| over the batch and both critics
  double q_abs_max = 0;         // max |Q_j(s, a)|
  double target_abs_max = 0;    // max |y| of the critic loss's targets (MDPO: Q's and V's)
  double log_std_min = 0;       // min log sigma of the current policy at the batch states
  double log_std_max = 0;       // max log sigma
  double log_term_abs_max = 0;  // max per-sample |l_q(a~|s)| (MDPO) or |log pi(a'|s')| (SAC)
  double actor_grad_norm = 0;   // norm of the policy's gradient
  double critic_grad_norm = 0;  // norm of the critics' (MDPO: and V's) gradient
  double critic_loss_max = 0;   // the critic loss itself, whose window mean would hide a spike

  // Folds one update into a window; `first`: the window's first update.
  void merge(const UpdateDiagnostics& o, bool first) {
    auto hi = [&](double& w, double v) { w = first || v > w || std::isnan(v) ? v : w; };
    auto lo = [&](double& w, double v) { w = first || v < w || std::isnan(v) ? v : w; };
    q_abs_mean = first ? o.q_abs_mean : q_abs_mean + o.q_abs_mean;
    hi(q_abs_max, o.q_abs_max);
    hi(target_abs_max, o.target_abs_max);
    lo(log_std_min, o.log_std_min);
    hi(log_std_max, o.log_std_max);
    hi(log_term_abs_max, o.log_term_abs_max);
    hi(actor_grad_norm, o.actor_grad_norm);
    hi(critic_grad_norm, o.critic_grad_norm);
    hi(critic_loss_max, o.critic_loss_max);
  }
};

struct UpdateMetrics {
  double actor_loss = 0;
  double critic_loss = 0;
  double coef = 0;       // alpha (SAC) or lambda (MDPO), the value used in this step
  double coef_loss = 0;  // 0 when the coefficient is fixed
  double entropy = 0;    // -mean(log pi) of the step's sample: the policy entropy estimate
  UpdateDiagnostics d;
  bool all_finite() const {
    return std::isfinite(actor_loss) && std::isfinite(critic_loss) && std::isfinite(coef) &&
           std::isfinite(coef_loss) && std::isfinite(entropy);
  }
};

namespace detail {
// max |x|, min x and max x of a node's values; NaN if any value is NaN (Eigen's maxCoeff may
// skip it), so that a diagnostic never hides one.
template <class M>
double abs_max(const M& m) {
  double r = 0;
  for (Index i = 0; i < m.size(); ++i) {
    const double v = std::abs(static_cast<double>(m.data()[i]));
    if (std::isnan(v)) return v;
    r = std::max(r, v);
  }
  return r;
}
template <class M>
std::pair<double, double> min_max(const M& m) {
  double lo = INFINITY, hi = -INFINITY;
  for (Index i = 0; i < m.size(); ++i) {
    const double v = static_cast<double>(m.data()[i]);
    if (std::isnan(v)) return {v, v};
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return {lo, hi};
}
}  // namespace detail

// The diagnostics of a step from its policy sample and its critic loss's parts (the gradient
// norms are the agent's to add, after each backward).
template <class T>
void diagnose(UpdateDiagnostics& d, const PolicySample<T>& s, const CriticParts<T>& c,
              Var<T> critic_loss) {
  const auto& q = c.q.value();
  double sum = 0;
  for (Index i = 0; i < q.size(); ++i) sum += std::abs(static_cast<double>(q.data()[i]));
  d.q_abs_mean = sum / static_cast<double>(q.size());
  d.q_abs_max = detail::abs_max(q);
  d.target_abs_max = detail::abs_max(c.target.value());
  if (c.v_target.id() >= 0) {
    const double v = detail::abs_max(c.v_target.value());
    d.target_abs_max = std::isnan(v) || v > d.target_abs_max ? v : d.target_abs_max;
  }
  std::tie(d.log_std_min, d.log_std_max) = detail::min_max(s.dist.log_std.value());
  d.log_term_abs_max = detail::abs_max(c.log_term.value());
  d.critic_loss_max = static_cast<double>(critic_loss.item());
}

class Agent {
 public:
  virtual ~Agent() = default;
  virtual const char* coef_name() const = 0;  // "alpha" or "lambda"
  // A 1 x act_dim action in [-1, 1] for a 1 x obs_dim observation; eps is 1 x act_dim noise
  // (ignored when deterministic).
  virtual void act(const Matrix<float>& obs, const Matrix<float>& eps, bool deterministic,
                   Matrix<float>& action) = 0;
  // One gradient step. eps and eps_next are B x act_dim standard normal noise.
  virtual UpdateMetrics update(const Batch<float>& batch, const Matrix<float>& eps,
                               const Matrix<float>& eps_next) = 0;
  virtual TanhGaussianPolicy<float>& policy() = 0;
  virtual void save(nn::TensorArchive& archive) const = 0;
  virtual void load(const nn::TensorArchive& archive) = 0;
};

}  // namespace mdpo::rl
