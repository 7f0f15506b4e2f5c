#include "rl/trainer.hpp"

#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>

#include "autodiff/threads.hpp"
#include "rl/algorithms.hpp"
#include "rl/config_table.hpp"
#include "rl/counters.hpp"
#include "rl/replay_buffer.hpp"
#include "rl/run_files.hpp"

namespace mdpo::rl {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
void on_signal(int sig) { g_stop_signal = sig; }

std::unique_ptr<Agent> make_agent(const TrainConfig& c, const env::Env& e) {
  const AgentConfig a = agent_config(c, e.obs_dim(), e.act_dim());
  return c.algo == Algo::kSac ? make_sac(a, c.seed) : make_mdpo(a, c.seed);
}

// [-1, 1] -> the env's [low, high].
void to_env_action(const env::Env& e, const Matrix<float>& a, std::vector<double>& out) {
  for (int i = 0; i < e.act_dim(); ++i) {
    out[i] = to_bounds(a(0, i), e.action_low()[i], e.action_high()[i]);
  }
}

void to_row(const std::vector<double>& v, Matrix<float>& row) {
  for (std::size_t i = 0; i < v.size(); ++i)
    row(0, static_cast<Index>(i)) = static_cast<float>(v[i]);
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

class Trainer {
 public:
  Trainer(const TrainConfig& c, std::ostream& log)
      : c_(c),
        log_(log),
        env_(env::make_env(c.env)),
        eval_env_(env::make_env(c.env)),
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

  TrainResult run() {
    ad::set_threads(static_cast<int>(c_.threads));
    ad::set_precision(c_.precision);
    remove_stale_temporaries();
    if (c_.resume && !files_.has_checkpoint() && fs::exists(files_.path("config.json")) &&
        !fs::exists(files_.path("policy.bin"))) {
      // Stopped before its first checkpoint: nothing of it can be kept, and the same seed gives
      // the same run, so it starts again from step 0 with the settings it was started with.
      log_ << "no checkpoint in " << c_.run_dir << " yet: starting the run again from step 0\n";
      files_.restart(config_json(c_), agent_->coef_name(), static_cast<int>(c_.eval_episodes));
      obs_ = env_->reset(c_.seed);
    } else if (c_.resume) {
      resume();
    } else {
      files_.start(config_json(c_), agent_->coef_name(), static_cast<int>(c_.eval_episodes));
      obs_ = env_->reset(c_.seed);
    }
    started_ = std::chrono::steady_clock::now();
    last_log_step_ = k_.step;
    auto old_int = std::signal(SIGINT, on_signal);
    auto old_term = std::signal(SIGTERM, on_signal);
    TrainResult result{c_.run_dir, last_eval_, false};
    const bool pausing = c_.pause_at > 0 && c_.pause_at < c_.total_timesteps;
    const std::int64_t stop_at = pausing ? c_.pause_at : c_.total_timesteps;
    bool reached = false;  // --stop-at-return: the run is finished
    while (k_.step < stop_at) {
      env_step();
      if (k_.step > c_.learning_starts) update();
      if (k_.step % c_.log_freq == 0) log_row();
      if (k_.step % c_.eval_freq == 0) evaluation();
      if (reached_return()) {
        reached = true;
        log_ << "\nthe evaluation at step " << k_.step << " reached --stop-at-return "
             << detail::fmt(*c_.stop_at_return) << "; the run ends here\n";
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
    if (!result.interrupted && pausing && !reached) {
      checkpoint();
      log_ << "\npaused at step " << k_.step << " (--pause-at " << c_.pause_at
           << "); checkpoint written, continue with --resume\n";
      result.paused = true;
    } else if (!result.interrupted) {
      checkpoint();
      nn::TensorArchive p;
      nn::save_parameters(p, "", agent_->policy().parameters());
      put_policy_meta(p, c_, env_->obs_dim(), env_->act_dim());
      files_.save_policy(p);
    }
    // Restored only now: a signal during the final writes lets them finish (they are atomic).
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
    result.last_eval = last_eval_;
    return result;
  }

 private:
  // A kill inside an atomic write leaves its temporary file (name.tmp.<pid>) behind.
  void remove_stale_temporaries() {
    std::error_code ec;
    if (!fs::is_directory(c_.run_dir, ec)) return;
    for (const auto& e : fs::directory_iterator(c_.run_dir, ec)) {
      if (e.path().filename().string().find(".tmp.") != std::string::npos) fs::remove(e.path(), ec);
    }
  }

  void env_step() {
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
    buffer_.add(obs_.data(), action_.data(), r.reward, env_->obs().data(), r.terminated,
                r.truncated);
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

  void update() {
    buffer_.sample(replay_, c_.batch_size, c_.timeout_terminal, batch_);
    noise_.fill_normal(eps_);
    noise_.fill_normal(eps_next_);
    const UpdateMetrics m = agent_->update(batch_, eps_, eps_next_);
    stop_if_not_finite(m);
    ++k_.updates;
    ++k_.win_updates;
    UpdateMetrics& s = k_.win_metrics;
    s.actor_loss += m.actor_loss;
    s.critic_loss += m.critic_loss;
    s.coef += m.coef;
    s.coef_loss += m.coef_loss;
    s.entropy += m.entropy;
  }

  // A NaN or infinity in a loss or coefficient would spread into every network within a step:
  // the run stops at once, naming the step and the quantity, its last checkpoint left intact.
  void stop_if_not_finite(const UpdateMetrics& m) const {
    for (auto [name, v] : {std::pair<const char*, double>{"actor loss", m.actor_loss},
                           {"critic loss", m.critic_loss},
                           {agent_->coef_name(), m.coef},
                           {"coefficient loss", m.coef_loss}}) {
      if (!std::isfinite(v)) {
        throw std::runtime_error("step " + std::to_string(k_.step) + ": the " + name + " is " +
                                 (std::isnan(v) ? "nan" : "infinite") +
                                 "; stopped (the last checkpoint is intact)");
      }
    }
  }

  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  }

  void log_row() {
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

  void progress_line(const ProgressRow& row) {
    const double eta =
        row.steps_per_second > 0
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

  static double mean(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? NAN : s / static_cast<double>(v.size());
  }

  void evaluation() {
    // Each evaluation has its own seed, so its episodes do not depend on when it ran.
    const std::uint64_t seed =
        nn::Rng::stream(c_.seed, "eval").next_u64() + static_cast<std::uint64_t>(k_.evals);
    last_eval_ = evaluate(*agent_, *eval_env_, static_cast<int>(c_.eval_episodes), seed);
    ++k_.evals;
    files_.append_eval(k_.step, last_eval_);
  }

  // Whether the latest evaluation, just made, reached --stop-at-return.
  bool reached_return() const {
    if (!c_.stop_at_return || k_.step % c_.eval_freq != 0 || last_eval_.empty()) {
      return false;
    }
    return mean(last_eval_) >= *c_.stop_at_return;
  }

  // The loop's random streams, by their names in the checkpoint.
  std::array<std::pair<const char*, nn::Rng*>, 3> rngs() {
    return {{{"explore", &explore_}, {"replay", &replay_}, {"update_noise", &noise_}}};
  }

  void checkpoint() {
    nn::TensorArchive a;
    agent_->save(a);
    buffer_.save(a, "replay");
    save_env_state(a, "env", env_->capture());
    for (auto [name, rng] : rngs()) save_rng(a, std::string("rng.") + name, *rng);
    k_.save(a);
    a.put("obs", Matrix<double>(Eigen::Map<const Matrix<double>>(obs_.data(), 1,
                                                                 static_cast<Index>(obs_.size()))));
    Matrix<double> last(1, static_cast<Index>(last_eval_.size()));
    for (std::size_t i = 0; i < last_eval_.size(); ++i)
      last(0, static_cast<Index>(i)) = last_eval_[i];
    a.put("last_eval", last);
    a.put<double>("time_s", Matrix<double>::Constant(1, 1, elapsed_before_ + elapsed()));
    put_policy_meta(a, c_, env_->obs_dim(), env_->act_dim());
    files_.save_checkpoint(a);  // records the CSV lengths and renames into place
  }

  void resume() {
    nn::TensorArchive a = files_.load_checkpoint();
    check_policy_meta(a, c_, env_->obs_dim(), env_->act_dim());
    agent_->load(a);
    buffer_.load(a, "replay");
    env_->restore(load_env_state(a, "env"));
    for (auto [name, rng] : rngs()) rng->set_state(load_rng(a, std::string("rng.") + name));
    k_.load(a, c_.total_timesteps, c_.eval_freq);
    if (a.get_int("env.steps") > k_.step) {
      throw nn::FormatError("checkpoint: env.steps exceeds the run's step");
    }
    Matrix<double> o(1, env_->obs_dim());
    a.get("obs", o);
    if (!o.allFinite()) throw nn::FormatError("checkpoint: the observation holds NaN or infinity");
    obs_.assign(o.data(), o.data() + o.size());
    Matrix<double> last(1, k_.evals > 0 ? c_.eval_episodes : 0);
    a.check_finite<double>("last_eval", last.rows(), last.cols());
    a.get("last_eval", last);
    last_eval_.assign(last.data(), last.data() + last.size());
    Matrix<double> time(1, 1);
    a.get("time_s", time);
    elapsed_before_ = time(0);
    files_.cut_to_checkpoint(a);  // everything loaded: only now are the files touched
    if (c_.config_changed) nn::write_file_atomic(files_.path("config.json"), config_json(c_));
    log_ << "resuming " << c_.run_dir << " at step " << k_.step << "\n";
  }

  TrainConfig c_;
  std::ostream& log_;
  std::unique_ptr<env::Env> env_, eval_env_;
  std::unique_ptr<Agent> agent_;
  ReplayBuffer buffer_;
  nn::Rng explore_, replay_, noise_;
  RunFiles files_;
  Counters k_;
  std::vector<double> obs_, last_eval_;
  Batch<float> batch_;
  Matrix<float> obs_row_, action_, act_eps_, eps_, eps_next_;
  std::vector<double> env_action_;
  double elapsed_before_ = 0;
  std::chrono::steady_clock::time_point started_;
  std::int64_t last_log_step_ = 0;
  double last_log_time_ = 0;
};

}  // namespace

std::vector<double> evaluate(Agent& agent, env::Env& e, int episodes, std::uint64_t seed) {
  return evaluate_policy(agent.policy(), e, episodes, seed);
}

std::vector<double> evaluate_policy(TanhGaussianPolicy<float>& policy, env::Env& e, int episodes,
                                    std::uint64_t seed) {
  Tape<float> tape;
  std::vector<double> returns;
  Matrix<float> obs(1, e.obs_dim()), action(1, e.act_dim()),
      eps = Matrix<float>::Zero(1, e.act_dim());
  std::vector<double> env_action(static_cast<std::size_t>(e.act_dim()));
  for (int k = 0; k < episodes; ++k) {
    to_row(k == 0 ? e.reset(seed) : e.reset(), obs);
    double ret = 0;
    while (true) {
      policy_action(policy, tape, obs, eps, /*deterministic=*/true, action);
      to_env_action(e, action, env_action);
      const env::StepResult r = e.step(env_action.data());
      ret += r.reward;
      if (r.terminated || r.truncated) break;
      to_row(e.obs(), obs);
    }
    returns.push_back(ret);
  }
  return returns;
}

TrainResult train(const TrainConfig& c, std::ostream& log) {
  Trainer t(c, log);
  return t.run();
}

std::vector<double> evaluate_saved_policy(const std::string& path, int episodes,
                                          std::uint64_t seed) {
  std::string file = path;
  if (fs::is_directory(path)) {
    file = fs::exists(fs::path(path) / "policy.bin") ? (fs::path(path) / "policy.bin").string()
                                                     : (fs::path(path) / "checkpoint.bin").string();
  }
  const nn::TensorArchive a = nn::TensorArchive::load(file);
  PolicyConfig pc;
  std::string env_id;
  read_policy_meta(a, pc, env_id);
  nn::Rng unused(0);
  TanhGaussianPolicy<float> policy(pc, unused);
  nn::load_parameters(a, "", policy.parameters());
  auto e = env::make_env(env_id);
  if (e->obs_dim() != pc.obs_dim || e->act_dim() != pc.act_dim) {
    throw nn::FormatError(file + ": the policy's sizes do not fit " + env_id);
  }
  return evaluate_policy(policy, *e, episodes, seed);
}

}  // namespace mdpo::rl
