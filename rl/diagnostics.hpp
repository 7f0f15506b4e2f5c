// What an update's own nodes say about it (issue 31: a divergence explains itself): the
// window diagnostics of progress.csv, and, for the steps --probe-steps names, one row per sample
// of the batch in RUN/probe.csv. Both read nodes the update computes anyway.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <tuple>
#include <utility>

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
  double mu_abs_max = 0;        // max |pre-squash mean| at the batch states: tanh(mu) is +-1 in
                                // float32 from 9.01, where MDPO-Tsallis's l_2 grows as cosh 2mu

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
    hi(mu_abs_max, o.mu_abs_max);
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
  d.mu_abs_max = detail::abs_max(s.dist.mu.value());
  d.log_term_abs_max = detail::abs_max(c.log_term.value());
  d.critic_loss_max = static_cast<double>(critic_loss.item());
}

// The per-sample rows of an update: where they go and the step they belong to.
struct Probe {
  std::ostream* out = nullptr;
  std::int64_t step = 0;
};

// RUN/probe.csv's header; write_probe's rows follow it.
inline const char* probe_header() {
  return "env_step,sample,reward,terminated,q1,q2,target,v,v_target,log_term,u_abs_max,"
         "log_std_min,log_std_max,l_max,l_max_dim,u_at_l_max,mu_at_l_max,log_std_at_l_max\n";
}

// One row per sample of the batch: its reward and end, the critics at (s, a), the target(s),
// the target's log term (l_q(a~|s) or log pi(a'|s')), and the policy's sample at s: the largest
// |u| (tanh rounds to exactly +-1 in float from |u| = 9.01), log sigma's range, and the largest
// per-dimension log-density l_i with its dimension, u, mu and log sigma.
template <class T>
void write_probe(const Probe& p, const Batch<T>& b, const PolicySample<T>& s,
                 const CriticParts<T>& c) {
  std::ostream& o = *p.out;
  const auto& q = c.q.value();
  const auto& u = s.u.value();
  const auto& mu = s.dist.mu.value();
  const auto& ls = s.dist.log_std.value();
  const auto& l = s.log_prob_dims.value();
  const bool mdpo = c.v.id() >= 0;
  for (Index i = 0; i < q.rows(); ++i) {
    Index j = 0;
    l.row(i).maxCoeff(&j);
    o << p.step << ',' << i << ',' << b.rewards(i, 0) << ',' << b.terminated(i, 0) << ',' << q(i, 0)
      << ',' << q(i, 1) << ',' << c.target.value()(i, 0) << ',';
    if (mdpo)
      o << c.v.value()(i, 0) << ',' << c.v_target.value()(i, 0);
    else
      o << ',';
    o << ',' << c.log_term.value()(i, 0) << ',' << u.row(i).cwiseAbs().maxCoeff() << ','
      << ls.row(i).minCoeff() << ',' << ls.row(i).maxCoeff() << ',' << l(i, j) << ',' << j << ','
      << u(i, j) << ',' << mu(i, j) << ',' << ls(i, j) << '\n';
  }
}

}  // namespace mdpo::rl
