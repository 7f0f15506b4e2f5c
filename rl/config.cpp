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

#include "rl/config_table.hpp"

namespace mdpo::rl {

namespace detail {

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

}  // namespace detail

using namespace detail;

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
