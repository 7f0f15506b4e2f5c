// The checks of a run's settings: ranges, presets and cross-flag rules (finalize), the settings
// that are legal but probably not meant (warnings), what may change on --resume, and the agent's
// settings projected from them (agent_config), and `mdpo train`'s settings from its arguments.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "autodiff/gemm.hpp"
#include "rl/config.hpp"
#include "rl/config_table.hpp"

namespace mdpo::rl {

using namespace detail;

namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw UsageError(message);
}

// Well-formed UTF-8: each lead byte followed by its continuation bytes, no overlong forms or
// surrogates (the rules nlohmann::json enforces when it writes a string).
bool valid_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const int n = b < 0x80           ? 0
                  : (b >> 5) == 0x6  ? 1
                  : (b >> 4) == 0xe  ? 2
                  : (b >> 3) == 0x1e ? 3
                                     : -1;
    if (n < 0 || i + n >= s.size()) return false;
    std::uint32_t cp = n == 0 ? b : b & (0x3f >> n);
    for (int k = 1; k <= n; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if ((c >> 6) != 0x2) return false;
      cp = cp << 6 | (c & 0x3f);
    }
    static constexpr std::uint32_t kMin[] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return false;
    i += static_cast<std::size_t>(n) + 1;
  }
  return true;
}

}  // namespace

std::vector<std::string> warnings(const TrainConfig& c) {
  std::vector<std::string> w;
  if (c.learning_starts >= c.total_timesteps)
    w.push_back("--learning-starts " + std::to_string(c.learning_starts) +
                " is not below --total-timesteps: the run makes no gradient step");
  if (c.eval_freq > c.total_timesteps)
    w.push_back("--eval-freq is above --total-timesteps: the run has no evaluation");
  if (c.log_freq > c.total_timesteps)
    w.push_back("--log-freq is above --total-timesteps: progress.csv stays empty");
  if (c.checkpoint_freq > c.total_timesteps)
    w.push_back("--checkpoint-freq is above --total-timesteps: the only checkpoint is the last");
  // Once lambda > c, with pi_k held (m > 1), the policy loss c l(a~; theta) + q (lambda - c)
  // l(a~; theta_k) rewards actions in pi_k's tails: without bound for the plain log, up to the
  // floor (density 1e-6 per dimension) for the q-log.
  if (c.algo != Algo::kSac && c.old_policy_interval > 1 && !c.step_at_least_lambda) {
    const double lambda0 = initial_coef(c);
    if (lambda0 > c.bregman_step)
      w.push_back("--lambda " + fmt(lambda0) + " is above --bregman-step " + fmt(c.bregman_step) +
                  ": with pi_k held for m > 1 steps the policy loss rewards actions in pi_k's "
                  "tails (measured, --log-type log: mdpo-auto, lambda 1.0, c 0.4 on "
                  "InvertedPendulum-v4 diverged within 4k steps)");
  }
  return w;
}

void check_resume_changes(const TrainConfig& saved, TrainConfig& now) {
  static const std::vector<std::string> allowed = {"total-timesteps", "threads", "checkpoint-freq",
                                                   "keep-checkpoints", "capture-video"};
  std::string refused;
  for (const Flag& f : flags()) {
    const std::string name = f.name, was = f.get(saved), is = f.get(now);
    if (!f.saved || name == "run-dir" || was == is) continue;
    const std::string change = name + ": " + was + " -> " + is;
    if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) {
      now.resume_changes.push_back(change);
      now.config_changed = true;
    } else {
      refused += (refused.empty() ? "" : ", ") + name + " (saved " + (was.empty() ? "none" : was) +
                 ", given " + (is.empty() ? "none" : is) + ")";
    }
  }
  if (!refused.empty()) {
    throw UsageError(
        "--resume: these flags differ from the run's config.json: " + refused +
        "; only total-timesteps, threads, checkpoint-freq, keep-checkpoints and capture-video may "
        "change on resume");
  }
}

void finalize(TrainConfig& c) {
  // config.json is JSON, so every setting must be text it can hold (found by tests/fuzz).
  for (const Flag& f : flags()) {
    require(valid_utf8(f.get(c)), "--" + std::string(f.name) + ": not valid UTF-8");
  }
  require(c.total_timesteps > 0, "--total-timesteps: must be positive");
  require(c.learning_starts >= 0, "--learning-starts: must not be negative");
  require(c.buffer_size > 0, "--buffer-size: must be positive");
  require(c.batch_size > 0, "--batch-size: must be positive");
  require(c.gamma > 0 && c.gamma <= 1, "--gamma: must be in (0, 1]");
  require(c.tau > 0 && c.tau <= 1, "--tau: must be in (0, 1]");
  require(c.policy_lr > 0 && c.q_lr > 0, "--policy-lr, --q-lr: must be positive");
  require(c.bregman_step > 0, "--bregman-step: must be positive");
  require(c.old_policy_interval >= 1, "--old-policy-interval: must be at least 1");
  require(c.eval_freq > 0 && c.eval_episodes > 0, "--eval-freq, --eval-episodes: must be positive");
  require(c.checkpoint_freq > 0 && c.log_freq > 0,
          "--checkpoint-freq, --log-freq: must be positive");
  require(c.threads >= 1 && c.threads <= 1024, "--threads: must be in [1, 1024]");
  if (c.precision != ad::Precision::fp32) {
    std::string why;
    require(ad::bf16_supported(&why), why);
  }
  // Counts that end up in an int (episodes, m) or in an allocation: ranges a run can have.
  require(c.eval_episodes <= 1'000'000, "--eval-episodes: must be at most 1000000");
  require(c.old_policy_interval <= 2'000'000'000,
          "--old-policy-interval: must be at most 2000000000");
  require(c.batch_size <= c.buffer_size, "--batch-size: must not exceed --buffer-size");
  require(c.pause_at >= 0, "--pause-at: must not be negative");
  require(c.keep_checkpoints >= 0 && c.keep_checkpoints <= 1000,
          "--keep-checkpoints: must be in [0, 1000]");
  require(c.tsallis_q >= 1 && c.tsallis_q <= 2, "--tsallis-q: must be in [1, 2]");
  for (const Index h : c.hidden) {
    require(h <= 100'000, "--hidden: layer sizes must be at most 100000");
  }
  // A flag of another algorithm is a mistake, not a setting to ignore.
  const TrainConfig defaults;
  const bool sac = c.algo == Algo::kSac;
  require(!sac || !c.lambda_, "--lambda: is MDPO's coefficient; SAC's is --alpha");
  require(sac || c.alpha == defaults.alpha, "--alpha: is SAC's coefficient; MDPO's is --lambda");
  require(sac || c.bregman == Bregman::kTsallis || c.tsallis_q == defaults.tsallis_q,
          "--tsallis-q: needs --bregman tsallis (kl is q = 1)");
  require(!sac || (c.bregman == defaults.bregman && c.tsallis_q == defaults.tsallis_q &&
                   c.bregman_step == defaults.bregman_step &&
                   c.step_at_least_lambda == defaults.step_at_least_lambda &&
                   c.old_policy_interval == defaults.old_policy_interval &&
                   c.policy_reg == defaults.policy_reg && c.log_type == defaults.log_type &&
                   c.old_term_scale == defaults.old_term_scale && c.policy_q == defaults.policy_q),
          "--bregman, --tsallis-q, --bregman-step, --bregman-step-at-least-lambda, "
          "--old-policy-interval, --policy-reg, --log-type, --old-term-scale, --policy-q: MDPO's "
          "settings, not SAC's");
  require(c.log_type == LogType::kQLog || c.bregman == Bregman::kKl,
          "--log-type log: is the plain log-density, for --bregman kl only (tsallis needs q-log)");
  require(c.policy_reg >= 0, "--policy-reg: must not be negative");
  require(c.squash_eps >= 0 && c.squash_eps < 1, "--squash-eps: must be in [0, 1)");
  require(c.mean_bound >= 0 && c.mean_bound <= 100, "--mean-bound: must be in [0, 100]");
  require(c.log_std_max > -5 && c.log_std_max <= 2, "--log-std-max: must be in (-5, 2]");
  require(c.log_std_min >= -20 && c.log_std_min < c.log_std_max,
          "--log-std-min: must be in [-20, --log-std-max)");
  require(log_std_min_fits(c.log_std_bound, c.log_std_min),
          "--log-std-min: sets the clamp's floor; --log-std-bound tanh's range starts at -5 "
          "(give -5 or leave it out)");
  require(c.tsallis_estimator == TsallisEstimator::kSample ||
              (c.bregman == Bregman::kTsallis && c.tsallis_q == 2 && c.squash_eps == 0),
          "--tsallis-estimator exact: needs --bregman tsallis --tsallis-q 2 and --squash-eps 0 "
          "(MDPO's l_2 is linear in the density only there)");
  if (!sac) {
    if (!c.lambda_) c.lambda_ = default_lambda(c.algo);
    require(c.lambda_->learned == (c.algo == Algo::kMdpoAuto),
            c.algo == Algo::kMdpo
                ? "--lambda: mdpo keeps lambda fixed: give a number (mdpo-auto learns it)"
                : "--lambda: mdpo-auto learns lambda: give auto or auto:<init>");
  }
  if (c.preset == Preset::kMdpoAutoReleased) {
    require(c.algo == Algo::kMdpoAuto, "--preset mdpo-auto-released: needs --algo mdpo-auto");
    TrainConfig preset = c;
    preset.old_policy_interval = 1;           // --sgd_steps=1: pi_k is re-copied after every step
    preset.bregman_step = 0.4;                // --klcoeff=0.4
    preset.bregman = Bregman::kKl;            // log_type = "log": Shannon log-probabilities...
    preset.log_type = LogType::kLog;          // ...plain, without the q-log's floor...
    preset.old_term_scale = 2.0;              // ...with --tsallis_coeff=2.0 on the old-policy term
    preset.deterministic_exploration = true;  // policy_tf.step(obs, deterministic=True)
    preset.timeout_terminal = true;           // plain SB2 buffer: done = terminal
    // The preset decides these: a flag (or config key) that asks otherwise is refused, not
    // overridden.
    for (const Flag& f : flags()) {
      const bool given = std::find(c.given.begin(), c.given.end(), f.name) != c.given.end();
      require(!given || f.get(c) == f.get(preset), "--preset mdpo-auto-released sets --" +
                                                       std::string(f.name) + " " + f.get(preset) +
                                                       "; drop the other value given");
    }
    c = preset;
  }
}

AgentConfig agent_config(const TrainConfig& c, Index obs_dim, Index act_dim) {
  AgentConfig a;
  a.obs_dim = obs_dim;
  a.act_dim = act_dim;
  a.hidden = c.hidden;
  a.log_std_bound = c.log_std_bound;
  a.squash_eps = c.squash_eps;
  a.mean_bound = c.mean_bound;
  a.log_std_max = c.log_std_max;
  a.log_std_min = c.log_std_min;
  a.gamma = c.gamma;
  a.tau = c.tau;
  a.policy_lr = c.policy_lr;
  a.q_lr = c.q_lr;
  a.coef_lr = 3e-4;
  a.auto_coef = c.algo == Algo::kSac ? c.alpha.learned : c.algo == Algo::kMdpoAuto;
  a.coef_init = initial_coef(c);
  a.coef_loss_form = c.coef_loss;
  a.bregman_step = c.bregman_step;
  a.step_at_least_lambda = c.step_at_least_lambda;
  a.policy_reg = c.policy_reg;
  a.log_type = c.log_type;
  a.tsallis_estimator = c.tsallis_estimator;
  a.policy_q = c.policy_q;
  a.tsallis_q = q_log_q(c);
  a.old_term_scale = old_term_scale(c);
  a.old_policy_interval = static_cast<int>(c.old_policy_interval);
  return a;
}

TrainConfig train_config(const std::vector<std::string>& args) {
  TrainConfig c = parse_train_args(args);
  if (c.resume) {
    if (c.run_dir.empty()) throw UsageError("--resume: needs --run-dir");
    if (!std::filesystem::exists(c.run_dir + "/config.json")) {
      throw UsageError("--resume: " + c.run_dir +
                       " has no config.json (stopped before it started): start it again with "
                       "its flags, without --resume");
    }
    const std::vector<std::string> saved_only = {"--config", c.run_dir + "/config.json"};
    std::vector<std::string> with_saved = saved_only;
    with_saved.insert(with_saved.end(), args.begin(), args.end());
    const TrainConfig saved = parse_train_args(saved_only);
    c = parse_train_args(with_saved);  // the run's settings, then the flags given now
    check_resume_changes(saved, c);
  }
  if (c.run_dir.empty()) {
    c.run_dir = "runs/" + c.env + "__" + name_of(c.algo) + "__" + std::to_string(c.seed) + "__" +
                std::to_string(static_cast<long long>(std::time(nullptr)));
  }
  finalize(c);
  return c;
}

}  // namespace mdpo::rl
