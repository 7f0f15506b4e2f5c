#include "rl/config.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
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

// The shortest decimal form that reads back as the same double; a whole number as one (-20, not
// the equally short -2e+01).
std::string fmt(double v) {
  char buf[32];
  if (v == std::trunc(v) && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

Coefficient parse_coef(const std::string& flag, const std::string& v) {
  if (v == "auto") return {true, std::nullopt};
  if (v.rfind("auto:", 0) == 0) {
    const double x = to_double(flag, v.substr(5));
    if (!(x > 0)) bad_value(flag, "auto:<positive number>", v);
    return {true, x};
  }
  const double x = to_double(flag, v);
  if (!(x >= 0)) bad_value(flag, "a non-negative number or auto[:init]", v);
  return {false, x};
}

}  // namespace detail

using namespace detail;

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

std::string hidden_text(const std::vector<Index>& h) {
  std::string s;
  for (const Index n : h) {
    if (!s.empty()) s += ',';
    s += std::to_string(n);
  }
  return s;
}

// The decisions beside the flags. MDPO-Auto's lambda starts at 0.2, MDPO's fixed value: with a
// real trust region (m > 1), lambda above c = 1/t_k makes the mirror-descent step unbounded
// (pi ~ pi_k^(1 - lambda/c) exp(Q/c)); starting at 1.0 with c = 0.4 collapses the policy within
// 1000 updates. The released preset starts at 1.0: there m = 1 and the old-policy term is the
// current policy. SAC's alpha starts at 1.0 (SB3).
Coefficient detail::default_lambda(Algo a) {
  return a == Algo::kMdpo ? Coefficient{false, 0.2} : Coefficient{};  // mdpo: fixed at 0.2
}

double initial_coef(const TrainConfig& c) {
  const Coefficient k = c.algo == Algo::kSac ? c.alpha : c.lambda_.value_or(default_lambda(c.algo));
  if (k.value) return *k.value;
  if (c.algo == Algo::kMdpoAuto && c.preset == Preset::kNone) return 0.2;
  return 1.0;
}

// KL is the q-logarithm with q = 1.
double q_log_q(const TrainConfig& c) { return c.bregman == Bregman::kTsallis ? c.tsallis_q : 1.0; }

// q (Eq. 7), unless the preset set the released code's 2.0 on the old-policy term only.
double old_term_scale(const TrainConfig& c) {
  return c.old_term_scale >= 0 ? c.old_term_scale : q_log_q(c);
}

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
  for (const auto& [name, value] : given) {
    find_flag(name).set(c, value);
    c.given.push_back(name);
  }
  return c;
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
