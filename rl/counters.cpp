#include "rl/counters.hpp"

#include <string>

namespace mdpo::rl {

namespace {

// The fields, by name: one list for both directions.
template <class C, class F, class G>
void each_field(C& k, F&& on_int, G&& on_double) {
  on_int("step", k.step);
  on_int("episodes", k.episodes);
  on_int("updates", k.updates);
  on_int("evals", k.evals);
  on_int("episode_length", k.episode_length);
  on_int("win_episodes", k.win_episodes);
  on_int("win_updates", k.win_updates);
  on_double("episode_return", k.episode_return);
  on_double("win_return_sum", k.win_return_sum);
  on_double("win_length_sum", k.win_length_sum);
  on_double("win_last_return", k.win_last_return);  // NaN: no episode ended in the window
  on_double("win_metrics.actor_loss", k.win_metrics.actor_loss);
  on_double("win_metrics.critic_loss", k.win_metrics.critic_loss);
  on_double("win_metrics.coef", k.win_metrics.coef);
  on_double("win_metrics.coef_loss", k.win_metrics.coef_loss);
  on_double("win_metrics.entropy", k.win_metrics.entropy);
}

// The window's diagnostics (issue 31), by name. Optional on load: a checkpoint of an older
// binary has none, and its first window after the resume then starts them afresh.
template <class C, class F>
void each_diagnostic(C& k, F&& on_double) {
  auto& d = k.win_metrics.d;
  on_double("q_abs_mean", d.q_abs_mean);
  on_double("q_abs_max", d.q_abs_max);
  on_double("target_abs_max", d.target_abs_max);
  on_double("log_std_min", d.log_std_min);
  on_double("log_std_max", d.log_std_max);
  on_double("log_term_abs_max", d.log_term_abs_max);
  on_double("actor_grad_norm", d.actor_grad_norm);
  on_double("critic_grad_norm", d.critic_grad_norm);
  on_double("critic_loss_max", d.critic_loss_max);
  on_double("mu_abs_max", d.mu_abs_max);
}

}  // namespace

void Counters::save(nn::TensorArchive& a) const {
  each_field(
      *this,
      [&](const char* name, std::int64_t v) { a.put_int(std::string("counters.") + name, v); },
      [&](const char* name, double v) {
        a.put(std::string("counters.") + name, Matrix<double>(Matrix<double>::Constant(1, 1, v)));
      });
  each_diagnostic(*this, [&](const char* name, double v) {
    a.put(std::string("counters.win_metrics.d.") + name,
          Matrix<double>(Matrix<double>::Constant(1, 1, v)));
  });
}

void Counters::load(const nn::TensorArchive& a, std::int64_t total, std::int64_t eval_freq) {
  Counters k;
  each_field(
      k, [&](const char* name, std::int64_t& v) { v = a.get_int(std::string("counters.") + name); },
      [&](const char* name, double& v) {
        Matrix<double> m(1, 1);
        a.get(std::string("counters.") + name, m);
        v = m(0);
      });
  bool diagnostics_finite = true;
  if (!a.contains("counters.win_metrics.d.q_abs_mean")) k.win_diagnostics_from = k.win_updates;
  each_diagnostic(k, [&](const char* name, double& v) {
    const std::string key = std::string("counters.win_metrics.d.") + name;
    if (!a.contains(key)) return;
    Matrix<double> m(1, 1);
    a.get(key, m);
    v = m(0);
    diagnostics_finite = diagnostics_finite && std::isfinite(v);
  });
  // A checksum proves a file intact, not sensible: a step of INT64_MIN ran practically forever.
  auto in = [](std::int64_t v, std::int64_t lo, std::int64_t hi) { return lo <= v && v <= hi; };
  const bool ok = in(k.step, 0, total) && in(k.episodes, 0, k.step) && in(k.updates, 0, k.step) &&
                  in(k.evals, 0, k.step / eval_freq + 1) && in(k.episode_length, 0, k.step) &&
                  in(k.win_episodes, 0, k.episodes) && in(k.win_updates, 0, k.updates) &&
                  std::isfinite(k.episode_return) && std::isfinite(k.win_return_sum) &&
                  std::isfinite(k.win_length_sum) && !std::isinf(k.win_last_return) &&
                  k.win_metrics.all_finite() && diagnostics_finite;
  if (!ok) {
    throw nn::FormatError("checkpoint: counters out of range (step " + std::to_string(k.step) +
                          " of " + std::to_string(total) + ", episodes " +
                          std::to_string(k.episodes) + ", updates " + std::to_string(k.updates) +
                          ")");
  }
  *this = k;
}

void save_rng(nn::TensorArchive& a, const std::string& prefix, const nn::Rng& rng) {
  for (std::size_t i = 0; i < 4; ++i) {
    a.put_int(prefix + "." + std::to_string(i), static_cast<std::int64_t>(rng.state()[i]));
  }
}

nn::Rng::State load_rng(const nn::TensorArchive& a, const std::string& prefix) {
  nn::Rng::State s;
  for (std::size_t i = 0; i < 4; ++i) {
    s[i] = static_cast<std::uint64_t>(a.get_int(prefix + "." + std::to_string(i)));
  }
  return s;
}

}  // namespace mdpo::rl
