#include "rl/config.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "autodiff/gemm.hpp"

namespace mdpo::rl {

namespace {

// One setting: its flag name, help text, and how it reads and prints itself.
struct Flag {
  const char* name;
  const char* help;
  std::function<void(TrainConfig&, const std::string&)> set;
  std::function<std::string(const TrainConfig&)> get;
  bool is_switch = false;  // takes no value
  bool saved = true;       // written into config.json
  bool is_text = false;    // a JSON string in config.json, even if it reads as a number
};

[[noreturn]] void bad_value(const std::string& flag, const std::string& what,
                            const std::string& v) {
  throw UsageError("--" + flag + ": expected " + what + ", got '" + v + "'");
}

std::int64_t to_int(const std::string& flag, const std::string& v) {
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end || errno) bad_value(flag, "an integer", v);
  return x;
}

double to_double(const std::string& flag, const std::string& v) {
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || errno || !std::isfinite(x)) bad_value(flag, "a finite number", v);
  return x;
}

std::string one_of(const std::string& flag, const std::string& v,
                   std::initializer_list<const char*> ok) {
  std::string list;
  for (const char* o : ok) {
    if (v == o) return v;
    list += std::string(list.empty() ? "" : ", ") + o;
  }
  bad_value(flag, "one of " + list, v);
}

// The shortest decimal form that reads back as the same double.
std::string fmt(double v) {
  char buf[32];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

#define MDPO_INT(field, flag, help)                                                      \
  {                                                                                      \
    flag, help, [](TrainConfig& c, const std::string& v) { c.field = to_int(flag, v); }, \
        [](const TrainConfig& c) { return std::to_string(c.field); }                     \
  }
#define MDPO_NUM(field, flag, help)                                                         \
  {                                                                                         \
    flag, help, [](TrainConfig& c, const std::string& v) { c.field = to_double(flag, v); }, \
        [](const TrainConfig& c) { return fmt(c.field); }                                   \
  }
#define MDPO_STR(field, flag, help)                                        \
  {                                                                        \
    flag, help, [](TrainConfig& c, const std::string& v) { c.field = v; }, \
        [](const TrainConfig& c) { return c.field; }, false, true, true    \
  }
#define MDPO_ENUM(field, flag, help, ...)                                                       \
  {                                                                                             \
    flag, help,                                                                                 \
        [](TrainConfig& c, const std::string& v) { c.field = one_of(flag, v, {__VA_ARGS__}); }, \
        [](const TrainConfig& c) { return c.field; }, false, true, true                         \
  }

const std::vector<Flag>& flags() {
  static const std::vector<Flag> table = {
      MDPO_ENUM(algo, "algo", "algorithm: sac, mdpo (fixed lambda) or mdpo-auto (learned lambda)",
                "sac", "mdpo", "mdpo-auto"),
      MDPO_STR(env, "env", "Gym id of the task"),
      {"seed", "the seed every random stream derives from",
       [](TrainConfig& c, const std::string& v) {
         const std::int64_t s = to_int("seed", v);
         if (s < 0) bad_value("seed", "a non-negative integer", v);
         c.seed = static_cast<std::uint64_t>(s);
       },
       [](const TrainConfig& c) { return std::to_string(c.seed); }},
      MDPO_INT(total_timesteps, "total-timesteps", "environment steps to train for"),
      MDPO_INT(learning_starts, "learning-starts", "uniform random steps before the first update"),
      MDPO_INT(buffer_size, "buffer-size", "replay buffer capacity (transitions)"),
      MDPO_INT(batch_size, "batch-size", "transitions per gradient step"),
      MDPO_NUM(gamma, "gamma", "discount factor"),
      MDPO_NUM(tau, "tau", "Polyak coefficient of the target networks"),
      MDPO_NUM(policy_lr, "policy-lr", "Adam learning rate of the policy"),
      MDPO_NUM(q_lr, "q-lr", "Adam learning rate of the critics"),
      MDPO_STR(alpha, "alpha", "SAC's entropy coefficient: a number, or auto[:init] (init 1.0)"),
      MDPO_STR(lambda_, "lambda",
               "MDPO's entropy coefficient: a number (mdpo), or auto[:init] (mdpo-auto; init 0.2, "
               "1.0 in the released preset)"),
      MDPO_ENUM(bregman, "bregman", "mirror-descent divergence: kl (q = 1) or tsallis", "kl",
                "tsallis"),
      MDPO_NUM(tsallis_q, "tsallis-q",
               "q of the Tsallis q-logarithm, in [1, 2] (with --bregman tsallis)"),
      MDPO_NUM(bregman_step, "bregman-step", "Bregman step size c = 1/t_k"),
      MDPO_INT(old_policy_interval, "old-policy-interval",
               "m: gradient steps between copies of pi into pi_k"),
      MDPO_NUM(policy_reg, "policy-reg",
               "MDPO's weight of the regularizer mean(mu^2) + mean(log_std^2) in the policy loss "
               "(the released code's 1e-3; 0: none)"),
      MDPO_ENUM(preset, "preset",
                "none, or mdpo-auto-released (the released MDPO-Auto code's settings)", "none",
                "mdpo-auto-released"),
      MDPO_INT(threads, "threads", "threads of the gradient step's matrix products"),
      MDPO_ENUM(precision, "precision",
                "fp32, or bf16: matrix products take bfloat16 inputs and accumulate in float "
                "(needs AVX-512 BF16 or AMX)",
                "fp32", "bf16"),
      MDPO_STR(run_dir, "run-dir", "output folder (default runs/{env}__{algo}__{seed}__{time})"),
      MDPO_INT(eval_freq, "eval-freq", "env steps between evaluations"),
      MDPO_INT(eval_episodes, "eval-episodes", "deterministic episodes per evaluation"),
      MDPO_STR(stop_at_return, "stop-at-return",
               "end the run at the first evaluation whose mean return reaches this (none: never)"),
      MDPO_INT(checkpoint_freq, "checkpoint-freq", "env steps between checkpoints"),
      MDPO_INT(log_freq, "log-freq", "env steps between rows of progress.csv"),
      {"resume", "continue the run in --run-dir from its latest checkpoint",
       [](TrainConfig& c, const std::string& v) {
         c.resume = one_of("resume", v, {"true", "false"}) == "true";
       },
       [](const TrainConfig& c) { return std::string(c.resume ? "true" : "false"); }, true, false},
      {"pause-at",
       "stop at this env step with a checkpoint and exit 0 as paused; --resume continues (0: "
       "never; not saved in config.json)",
       [](TrainConfig& c, const std::string& v) { c.pause_at = to_int("pause-at", v); },
       [](const TrainConfig& c) { return std::to_string(c.pause_at); }, false, false},
      MDPO_STR(hidden, "hidden", "hidden layer sizes of every network, comma-separated"),
      MDPO_ENUM(log_std_bound, "log-std-bound", "clamp ([-20, 2], SB3) or tanh ([-5, 2], CleanRL)",
                "clamp", "tanh"),
      MDPO_ENUM(coef_loss, "coef-loss",
                "entropy coefficient loss: log (-log c (log pi + H)) or direct", "log", "direct"),
  };
  return table;
}

const Flag& find_flag(const std::string& name) {
  for (const Flag& f : flags()) {
    if (name == f.name) return f;
  }
  throw UsageError("unknown flag --" + name + " (see mdpo train --help)");
}

// "auto", "auto:0.25" or a number: {learned, value}.
std::pair<bool, double> parse_coef(const std::string& flag, const std::string& v) {
  if (v == "auto") return {true, 1.0};
  if (v.rfind("auto:", 0) == 0) {
    const double x = to_double(flag, v.substr(5));
    if (!(x > 0)) bad_value(flag, "auto:<positive number>", v);
    return {true, x};
  }
  const double x = to_double(flag, v);
  if (!(x >= 0)) bad_value(flag, "a non-negative number or auto[:init]", v);
  return {false, x};
}

std::vector<Index> parse_hidden(const std::string& v) {
  std::vector<Index> sizes;
  std::stringstream s(v);
  std::string part;
  while (std::getline(s, part, ',')) {
    const std::int64_t n = to_int("hidden", part);
    if (n <= 0) bad_value("hidden", "positive layer sizes", v);
    sizes.push_back(n);
  }
  if (sizes.empty()) bad_value("hidden", "comma-separated layer sizes", v);
  return sizes;
}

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

TrainConfig parse_train_args(const std::vector<std::string>& args) {
  TrainConfig c;
  std::vector<std::pair<std::string, std::string>> given;
  std::string config_file;
  bool config_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0)
      throw UsageError("unexpected argument '" + a + "' (flags start with --)");
    std::string name = a.substr(2), value;
    const auto eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const bool is_switch = name != "config" && find_flag(name).is_switch;
    if (!inline_value && !is_switch) {
      if (i + 1 >= args.size()) throw UsageError("--" + name + ": missing value");
      value = args[++i];
    }
    if (!inline_value && is_switch) value = "true";
    if (name == "config") {
      if (value.empty()) throw UsageError("--config: needs a file name");
      config_file = value;
      config_given = true;
    } else {
      find_flag(name);  // unknown flags fail here, before anything is read
      given.emplace_back(name, value);
    }
  }
  if (config_given) apply_config_file(config_file, c);
  for (const auto& [name, value] : given) find_flag(name).set(c, value);
  return c;
}

namespace {

nlohmann::json settings_json(const TrainConfig& c) {
  nlohmann::json j = nlohmann::json::object();
  for (const Flag& f : flags()) {
    if (!f.saved) continue;
    const std::string v = f.get(c);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (f.is_switch) {
      j[f.name] = v == "true";
    } else if (f.is_text) {  // --run-dir 1e5 stays "1e5" (found by tests/fuzz/fuzz_flags)
      j[f.name] = v;
    } else if (!v.empty() && !*end && v.find_first_not_of("0123456789-") == std::string::npos) {
      j[f.name] = std::stoll(v);
    } else if (!v.empty() && !*end) {
      j[f.name] = x;
    } else {
      j[f.name] = v;
    }
  }
  return j;
}

}  // namespace

void apply_config_file(const std::string& path, TrainConfig& c) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw UsageError("--config " + path + ": is a folder, not a JSON file");
  std::ifstream in(path);
  if (!in) throw UsageError("--config " + path + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  apply_config_json(text.str(), "--config " + path, c);
}

void apply_config_json(const std::string& text, const std::string& origin, TrainConfig& c) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(origin + ": not valid JSON (" + e.what() + ")");
  }
  if (j.is_object() && j.contains("settings") && j["settings"].is_object()) {  // a run's
    if (j.contains("resume_changes") && j["resume_changes"].is_array()) {
      c.resume_changes.clear();
      for (const auto& x : j["resume_changes"]) {
        if (x.is_string()) c.resume_changes.push_back(x.get<std::string>());
      }
    }
    j = j["settings"];
  }
  if (!j.is_object()) throw UsageError(origin + ": expected a JSON object of flag names to values");
  for (const auto& [key, value] : j.items()) {
    const Flag* flag = nullptr;
    for (const Flag& f : flags()) {
      if (key == f.name) flag = &f;
    }
    if (!flag) throw UsageError(origin + ": unknown key '" + key + "'");
    std::string v;
    if (value.is_string()) {
      v = value.get<std::string>();
    } else if (value.is_boolean()) {
      v = value.get<bool>() ? "true" : "false";
    } else if (value.is_number_unsigned()) {
      v = std::to_string(value.get<std::uint64_t>());  // read as the flag reads it: range-checked
    } else if (value.is_number_integer()) {
      v = std::to_string(value.get<std::int64_t>());
    } else if (value.is_number()) {
      v = fmt(value.get<double>());
    } else {
      throw UsageError(origin + ": key '" + key + "' needs a string, number or boolean");
    }
    try {
      flag->set(c, v);
    } catch (const UsageError& e) {
      throw UsageError(origin + ": " + e.what());
    }
  }
}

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
  // The policy loss c l(a~; theta) + q (lambda - c) l(a~; theta_k) has no minimum once lambda > c
  // and pi_k is held (m > 1): it then rewards actions ever further in pi_k's tails.
  if (c.algo != "sac" && c.old_policy_interval > 1) {
    const double lambda0 = agent_config(c, 1, 1).coef_init;
    if (lambda0 > c.bregman_step)
      w.push_back("--lambda " + fmt(lambda0) + " is above --bregman-step " + fmt(c.bregman_step) +
                  ": with pi_k held for m > 1 steps the policy loss has no minimum (measured: "
                  "mdpo-auto, lambda 1.0, c 0.4 on InvertedPendulum-v4 diverged within 4k steps)");
  }
  return w;
}

void check_resume_changes(const TrainConfig& saved, TrainConfig& now) {
  static const std::vector<std::string> allowed = {"total-timesteps", "threads", "checkpoint-freq"};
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
    throw UsageError("--resume: these flags differ from the run's config.json: " + refused +
                     "; only total-timesteps, threads and checkpoint-freq may change on resume");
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
  if (c.precision == "bf16") {
    std::string why;
    require(ad::bf16_supported(&why), why);
  }
  // Counts that end up in an int (episodes, m) or in an allocation: ranges a run can have.
  require(c.eval_episodes <= 1'000'000, "--eval-episodes: must be at most 1000000");
  require(c.old_policy_interval <= 2'000'000'000,
          "--old-policy-interval: must be at most 2000000000");
  require(c.batch_size <= c.buffer_size, "--batch-size: must not exceed --buffer-size");
  require(c.pause_at >= 0, "--pause-at: must not be negative");
  if (c.stop_at_return != "none") to_double("stop-at-return", c.stop_at_return);
  require(c.tsallis_q >= 1 && c.tsallis_q <= 2, "--tsallis-q: must be in [1, 2]");
  for (const Index h : parse_hidden(c.hidden)) {
    require(h <= 100'000, "--hidden: layer sizes must be at most 100000");
  }
  // A flag of another algorithm is a mistake, not a setting to ignore.
  const TrainConfig defaults;
  require(c.algo != "sac" || c.lambda_.empty(),
          "--lambda: is MDPO's coefficient; SAC's is --alpha");
  require(c.algo == "sac" || c.alpha == defaults.alpha,
          "--alpha: is SAC's coefficient; MDPO's is --lambda");
  require(c.algo == "sac" || c.bregman == "tsallis" || c.tsallis_q == defaults.tsallis_q,
          "--tsallis-q: needs --bregman tsallis (kl is q = 1)");
  require(c.algo != "sac" || (c.bregman == defaults.bregman && c.tsallis_q == defaults.tsallis_q &&
                              c.bregman_step == defaults.bregman_step &&
                              c.old_policy_interval == defaults.old_policy_interval &&
                              c.policy_reg == defaults.policy_reg),
          "--bregman, --tsallis-q, --bregman-step, --old-policy-interval, --policy-reg: MDPO's "
          "settings, not SAC's");
  require(c.policy_reg >= 0, "--policy-reg: must not be negative");
  if (c.algo == "sac") {
    parse_coef("alpha", c.alpha);
  } else {
    if (c.lambda_.empty()) c.lambda_ = c.algo == "mdpo" ? "0.2" : "auto";
    const bool learned = parse_coef("lambda", c.lambda_).first;
    require(learned == (c.algo == "mdpo-auto"),
            c.algo == "mdpo"
                ? "--lambda: mdpo keeps lambda fixed: give a number (mdpo-auto learns it)"
                : "--lambda: mdpo-auto learns lambda: give auto or auto:<init>");
  }
  if (c.preset == "mdpo-auto-released") {
    require(c.algo == "mdpo-auto", "--preset mdpo-auto-released: needs --algo mdpo-auto");
    // The preset decides these: a flag that asks otherwise is refused, not overridden.
    auto preset_sets = [&](bool keeps, const char* flag, const char* value) {
      require(keeps, std::string("--preset mdpo-auto-released sets --") + flag + " " + value +
                         "; drop the other value given");
    };
    preset_sets(c.old_policy_interval == defaults.old_policy_interval || c.old_policy_interval == 1,
                "old-policy-interval", "1");
    preset_sets(c.bregman_step == 0.4, "bregman-step", "0.4");
    preset_sets(c.bregman == "kl" && c.tsallis_q == defaults.tsallis_q, "bregman", "kl");
    c.old_policy_interval = 1;           // --sgd_steps=1: pi_k is re-copied after every step
    c.bregman_step = 0.4;                // --klcoeff=0.4
    c.bregman = "kl";                    // log_type = "log": Shannon log-probabilities...
    c.old_term_scale = 2.0;              // ...with --tsallis_coeff=2.0 on the old-policy term only
    c.deterministic_exploration = true;  // policy_tf.step(obs, deterministic=True)
    c.timeout_terminal = true;           // plain SB2 buffer: done = terminal
  }
}

AgentConfig agent_config(const TrainConfig& c, Index obs_dim, Index act_dim) {
  AgentConfig a;
  a.obs_dim = obs_dim;
  a.act_dim = act_dim;
  a.hidden = parse_hidden(c.hidden);
  a.log_std_bound = c.log_std_bound == "tanh" ? LogStdBound::kTanh : LogStdBound::kClamp;
  a.gamma = c.gamma;
  a.tau = c.tau;
  a.policy_lr = c.policy_lr;
  a.q_lr = c.q_lr;
  a.coef_lr = 3e-4;
  const auto [learned, value] =
      parse_coef(c.algo == "sac" ? "alpha" : "lambda", c.algo == "sac" ? c.alpha : c.lambda_);
  a.auto_coef = learned;
  a.coef_init = value;
  if (c.algo == "mdpo-auto" && c.lambda_ == "auto" && c.preset == "none") {
    // With a real trust region (m > 1), lambda above c = 1/t_k makes the mirror-descent step
    // unbounded (pi ~ pi_k^(1 - lambda/c) exp(Q/c)); starting at 1.0 with c = 0.4 collapses the
    // policy within 1000 updates. Start at MDPO's fixed value instead. The released preset keeps
    // 1.0: there m = 1 and the old-policy term is the current policy.
    a.coef_init = 0.2;
  }
  a.coef_loss_form = c.coef_loss == "direct" ? CoefLossForm::kDirect : CoefLossForm::kLog;
  a.bregman_step = c.bregman_step;
  a.policy_reg = c.policy_reg;
  a.tsallis_q = c.bregman == "tsallis" ? c.tsallis_q : 1.0;
  a.old_term_scale = c.old_term_scale >= 0 ? c.old_term_scale : a.tsallis_q;
  a.old_policy_interval = static_cast<int>(c.old_policy_interval);
  return a;
}

std::string config_json(const TrainConfig& c) {
  nlohmann::json j;
  j["settings"] = settings_json(c);
  j["effective"] = {{"deterministic_exploration", c.deterministic_exploration},
                    {"timeout_terminal", c.timeout_terminal},
                    {"old_term_scale", agent_config(c, 1, 1).old_term_scale},
                    {"q_log_q", agent_config(c, 1, 1).tsallis_q}};
  if (!c.resume_changes.empty()) j["resume_changes"] = c.resume_changes;
  j["mdpo"] = {
      {"version", MDPO_VERSION}, {"git_commit", MDPO_GIT_COMMIT}, {"build", MDPO_BUILD_FLAGS}};
  return j.dump(2) + "\n";
}

std::string train_help() {
  std::ostringstream s;
  s << "usage: mdpo train [--config FILE] [--flag value ...]\n\n"
       "Trains an agent and writes config.json, progress.csv, eval.csv, checkpoints and the final\n"
       "policy into its run folder. Flags override the config file (a JSON object of the same\n"
       "names, or a run's config.json).\n\n";
  const TrainConfig defaults;
  for (const Flag& f : flags()) {
    std::string d = f.get(defaults);
    if (std::string(f.name) == "lambda") d = "0.2 for mdpo, auto for mdpo-auto";
    s << "  --" << f.name << (f.is_switch ? "" : " V") << "\n      " << f.help
      << " (default: " << (d.empty() ? "none" : d) << ")\n";
  }
  s << "  --config FILE\n      read settings from a JSON file first\n";
  return s.str();
}

}  // namespace mdpo::rl
