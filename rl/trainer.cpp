#include "rl/trainer.hpp"

#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>

#include "autodiff/threads.hpp"
#include "mujoco_env/render.hpp"
#include "mujoco_env/video.hpp"
#include "rl/algorithms.hpp"
#include "rl/config_table.hpp"
#include "rl/counters.hpp"
#include "rl/replay_buffer.hpp"
#include "rl/run_files.hpp"
#include "rl/trainer_run.hpp"
#include "rl/video.hpp"

namespace mdpo::rl {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
void on_signal(int sig) { g_stop_signal = sig; }

// SIGINT and SIGTERM stop the loop at a step boundary while a run is on; the caller's handlers
// come back however the run ends (an exception too: Python's Ctrl-C after a Diverged run).
class StopSignals {
 public:
  StopSignals()
      : old_int_(std::signal(SIGINT, on_signal)), old_term_(std::signal(SIGTERM, on_signal)) {
    g_stop_signal = 0;
  }
  ~StopSignals() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

std::unique_ptr<env::Env> new_env(const TrainConfig& c, const TrainHooks& hooks) {
  std::unique_ptr<env::Env> e = hooks.make_env ? hooks.make_env() : env::make_env(c.env);
  if (!e) throw UsageError("the run's environment factory made no environment");
  return e;
}

std::unique_ptr<Agent> make_agent(const TrainConfig& c, const env::Env& e) {
  const AgentConfig a = agent_config(c, e.obs_dim(), e.act_dim());
  return c.algo == Algo::kSac ? make_sac(a, c.seed) : make_mdpo(a, c.seed);
}

// The buffer capacity, if its floats fit in this machine's memory; else a UsageError saying how
// much it would take (a buffer past it would be killed by the kernel on first touch, not fail).
Index fitting_capacity(std::int64_t capacity, const env::Env& e) {
  const double bytes =
      static_cast<double>(capacity) * 4.0 * static_cast<double>(2 * e.obs_dim() + e.act_dim() + 3);
  const double memory =
      static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (memory > 0 && bytes > 0.9 * memory) {
    char msg[200];
    std::snprintf(msg, sizeof msg,
                  "--buffer-size %lld: the replay buffer needs %.1f GiB, this machine has %.1f",
                  static_cast<long long>(capacity), bytes / (1 << 30), memory / (1 << 30));
    throw UsageError(msg);
  }
  return capacity;
}

}  // namespace

namespace detail {

Trainer::Trainer(const TrainConfig& c, std::ostream& log, const TrainHooks& hooks)
    : c_(c),
      log_(log),
      hooks_(hooks),
      env_(new_env(c, hooks)),
      eval_env_(new_env(c, hooks)),
      agent_(make_agent(c, *env_)),
      buffer_(fitting_capacity(c.buffer_size, *env_), env_->obs_dim(), env_->act_dim()),
      explore_(nn::Rng::stream(c.seed, "explore")),
      replay_(nn::Rng::stream(c.seed, "replay")),
      noise_(nn::Rng::stream(c.seed, "update_noise")),
      files_(c.run_dir),
      obs_row_(1, env_->obs_dim()),
      action_(1, env_->act_dim()),
      act_eps_(1, env_->act_dim()),
      eps_(c.batch_size, env_->act_dim()),
      eps_next_(c.batch_size, env_->act_dim()),
      env_action_(static_cast<std::size_t>(env_->act_dim())) {}

TrainResult Trainer::run() {
  ad::set_threads(static_cast<int>(c_.threads));
  ad::set_precision(c_.precision);
  if (c_.capture_video) {  // fail now, not at the first evaluation
    env::require_ffmpeg();
    env::Renderer probe(*eval_env_, 16, 16);
  }
  begin();
  started_ = std::chrono::steady_clock::now();
  last_log_step_ = k_.step;
  std::optional<StopSignals> signals(std::in_place);
  TrainResult result{c_.run_dir, last_eval_, false};
  const bool pausing = c_.pause_at > 0 && c_.pause_at < c_.total_timesteps;
  const std::int64_t stop_at = pausing ? c_.pause_at : c_.total_timesteps;
  bool reached = false;  // --stop-at-return: the run is finished
  while (k_.step < stop_at) {
    env_step();
    if (k_.step > c_.learning_starts) update();
    bool go_on = true;
    if (k_.step % c_.log_freq == 0) {
      log_row();
      go_on = told(false);
    }
    if (k_.step % c_.eval_freq == 0) {
      evaluation();
      go_on = told(true) && go_on;
    }
    if (reached_return()) {
      reached = true;
      log_ << "\nthe evaluation at step " << k_.step << " reached --stop-at-return "
           << detail::fmt(*c_.stop_at_return) << "; the run ends here\n";
      break;
    }
    if (!go_on) {
      checkpoint();
      log_ << "\nstopped by the progress callback at step " << k_.step
           << "; checkpoint written, continue with --resume\n";
      result.stopped = true;
      break;
    }
    if (k_.step % c_.checkpoint_freq == 0) checkpoint();
    if (g_stop_signal) {
      checkpoint();
      log_ << "\nstopped by signal " << g_stop_signal << " at step " << k_.step
           << "; checkpoint written, continue with --resume\n";
      result.interrupted = true;
      result.signal = g_stop_signal;
      break;
    }
  }
  result.step = k_.step;
  const bool ended = result.interrupted || result.stopped;  // with a checkpoint already
  if (!ended && pausing && !reached) {
    checkpoint();
    log_ << "\npaused at step " << k_.step << " (--pause-at " << c_.pause_at
         << "); checkpoint written, continue with --resume\n";
    result.paused = true;
  } else if (!ended) {
    save_final();
  }
  // Restored only now: a signal during the final writes lets them finish (they are atomic).
  signals.reset();
  result.last_eval = last_eval_;
  return result;
}

void Trainer::env_step() {
  if (k_.step < c_.learning_starts) {
    for (Index i = 0; i < action_.cols(); ++i)
      action_(0, i) = static_cast<float>(explore_.uniform(-1, 1));
  } else {
    to_row(obs_, obs_row_);
    if (!c_.deterministic_exploration) explore_.fill_normal(act_eps_);
    agent_->act(obs_row_, act_eps_, c_.deterministic_exploration, action_);
  }
  to_env_action(*env_, action_, env_action_);
  const env::StepResult r = env_->step(env_action_.data());
  buffer_.add(obs_.data(), action_.data(), r.reward, env_->obs().data(), r.terminated, r.truncated);
  ++k_.step;
  k_.episode_return += r.reward;
  ++k_.episode_length;
  if (r.terminated || r.truncated) {
    ++k_.episodes;
    ++k_.win_episodes;
    k_.win_return_sum += k_.episode_return;
    k_.win_length_sum += static_cast<double>(k_.episode_length);
    k_.win_last_return = k_.episode_return;
    k_.episode_return = 0;
    k_.episode_length = 0;
    obs_ = env_->reset();
  } else {
    obs_ = env_->obs();
  }
}

void Trainer::update() {
  buffer_.sample(replay_, c_.batch_size, c_.timeout_terminal, batch_);
  noise_.fill_normal(eps_);
  noise_.fill_normal(eps_next_);
  const bool probing = c_.probe_to > 0 && k_.step >= c_.probe_from && k_.step <= c_.probe_to;
  if (probing) {
    if (!probe_out_.is_open()) {
      const bool fresh = !fs::exists(files_.path("probe.csv"));
      probe_out_.open(files_.path("probe.csv"), std::ios::app);
      if (fresh) probe_out_ << probe_header();
    }
    probe_.step = k_.step;
    probe_.out = &probe_out_;
  }
  agent_->probe = probing ? &probe_ : nullptr;
  const UpdateMetrics m = agent_->update(batch_, eps_, eps_next_);
  if (probing && !probe_out_) throw std::runtime_error("cannot write " + files_.path("probe.csv"));
  stop_if_not_finite(m);
  UpdateMetrics& s = k_.win_metrics;
  s.d.merge(m.d, k_.win_updates == k_.win_diagnostics_from);
  ++k_.updates;
  ++k_.win_updates;
  s.actor_loss += m.actor_loss;
  s.critic_loss += m.critic_loss;
  s.coef += m.coef;
  s.coef_loss += m.coef_loss;
  s.entropy += m.entropy;
}

// A NaN or infinity in a loss or coefficient would spread into every network within a step:
// the run stops at once, naming the step and the first non-finite quantity in the order the
// step computes them (the target's log term, the targets, the Q values, the critic loss and its
// gradient, the policy loss and its gradient, the coefficient), with the loss it belongs to.
// Its last checkpoint, written before this step, is left intact.
void Trainer::stop_if_not_finite(const UpdateMetrics& m) const {
  const UpdateDiagnostics& d = m.d;
  const std::pair<const char*, double> order[] = {
      {"critic loss's log term", d.log_term_abs_max},
      {"critic loss's target (max |y|)", d.target_abs_max},
      {"critic loss's Q(s, a) (max |Q|)", d.q_abs_max},
      {"critic loss", m.critic_loss},
      {"critic loss's gradient norm", d.critic_grad_norm},
      {"policy's mean (max |mu|)", d.mu_abs_max},
      {"policy's log sigma", d.log_std_max - d.log_std_min},
      {"actor loss", m.actor_loss},
      {"actor loss's gradient norm", d.actor_grad_norm},
      {agent_->coef_name(), m.coef},
      {"coefficient loss", m.coef_loss}};
  for (const auto& [what, v] : order) {
    if (std::isfinite(v)) continue;
    std::string name = what;
    if (&what == &order[0].first) {  // say which log term
      name += c_.algo == Algo::kSac ? " log pi(a'|s') (max |.|)" : " l_q(a~|s) (max |.|)";
    }
    throw Diverged("step " + std::to_string(k_.step) + ": the " + name + " is " +
                   (std::isnan(v) ? "nan" : "infinite") + "; stopped (" + kept_checkpoint() + ")");
  }
}

std::string Trainer::kept_checkpoint() const {
  return last_checkpoint_step_ < 0 ? std::string("no checkpoint was written yet")
                                   : "the last checkpoint, at step " +
                                         std::to_string(last_checkpoint_step_) + ", is intact";
}

double Trainer::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

void Trainer::log_row() {
  const double e = elapsed();
  // The rate over this window (its steps since the previous row, in this process).
  const double window = e - last_log_time_;
  const double sps = window > 0 ? static_cast<double>(k_.step - last_log_step_) / window : 0;
  last_log_time_ = e;
  last_log_step_ = k_.step;
  ProgressRow row{k_.step,
                  k_.episodes,
                  k_.win_episodes,
                  k_.win_return_sum,
                  k_.win_length_sum,
                  k_.win_last_return,
                  k_.win_updates,
                  k_.win_metrics,
                  k_.win_updates - k_.win_diagnostics_from,
                  sps,
                  elapsed_before_ + e};
  files_.append_progress(row);
  progress_line(row);
  Counters next;  // a new window; the run's totals and the open episode carry over
  next.step = k_.step;
  next.episodes = k_.episodes;
  next.updates = k_.updates;
  next.evals = k_.evals;
  next.episode_return = k_.episode_return;
  next.episode_length = k_.episode_length;
  k_ = next;
}

void Trainer::progress_line(const ProgressRow& row) {
  const double eta = row.steps_per_second > 0
                         ? static_cast<double>(c_.total_timesteps - k_.step) / row.steps_per_second
                         : 0;
  char coef[32] = "-";  // before the first update there is no coefficient to show
  if (row.updates) std::snprintf(coef, sizeof coef, "%.4g", row.metrics.coef / row.updates);
  char line[256];
  std::snprintf(line, sizeof line, "step %lld/%lld  %.0f steps/s  ETA %.0fs  eval %s  %s %s",
                static_cast<long long>(k_.step), static_cast<long long>(c_.total_timesteps),
                row.steps_per_second, eta,
                last_eval_.empty() ? "-" : std::to_string(mean(last_eval_)).c_str(),
                agent_->coef_name(), coef);
  if (isatty(STDERR_FILENO)) {
    log_ << '\r' << line << "\x1b[K" << std::flush;
  } else {
    log_ << line << '\n';
  }
}

double Trainer::mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

void Trainer::evaluation() {
  // Each evaluation has its own seed, so its episodes do not depend on when it ran.
  const std::uint64_t seed =
      nn::Rng::stream(c_.seed, "eval").next_u64() + static_cast<std::uint64_t>(k_.evals);
  const int episodes = static_cast<int>(c_.eval_episodes);
  if (c_.capture_video) {  // the same episodes, the first one also drawn (CleanRL's capture)
    VideoOptions video;
    video.files = {files_.video_path("step_" + std::to_string(k_.step) + ".mp4")};
    video.episodes = 1;
    last_eval_ = evaluate_with_video(agent_->policy(), *eval_env_, episodes, seed, video);
  } else {
    last_eval_ = evaluate(*agent_, *eval_env_, episodes, seed);
  }
  ++k_.evals;
  files_.append_eval(k_.step, last_eval_);
}

bool Trainer::told(bool evaluated) {
  if (!hooks_.on_progress) return true;
  TrainProgress p;
  p.step = k_.step;
  p.episodes = k_.episodes;
  p.updates = k_.updates;
  p.evaluated = evaluated;
  p.last_eval = last_eval_;
  return hooks_.on_progress(p);
}

// Whether the latest evaluation, just made, reached --stop-at-return.
bool Trainer::reached_return() const {
  if (!c_.stop_at_return || k_.step % c_.eval_freq != 0 || last_eval_.empty()) {
    return false;
  }
  return mean(last_eval_) >= *c_.stop_at_return;
}

}  // namespace detail

TrainResult train(const TrainConfig& c, std::ostream& log, const TrainHooks& hooks) {
  detail::Trainer t(c, log, hooks);
  return t.run();
}

}  // namespace mdpo::rl
