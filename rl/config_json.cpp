// config.json: every setting written as JSON (the flag table's own text forms), and a JSON
// object of flag names read back through the same table, so a file and the flags parse alike.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mdpo_git_commit.hpp"  // generated at every build: MDPO_GIT_COMMIT
#include "rl/config.hpp"
#include "rl/config_table.hpp"

namespace mdpo::rl {

using namespace detail;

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
  bool run_file = false;
  if (j.is_object() && j.contains("settings") && j["settings"].is_object()) {  // a run's
    run_file = true;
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
    c.given.push_back(key);
    try {
      flag->set(c, v);
    } catch (const UsageError& e) {
      throw UsageError(origin + ": " + e.what());
    }
  }
  // A run written before --log-type existed took the plain log at q = 1 (and the q-log, floored,
  // at q != 1): resumed, it goes on as it began.
  if (run_file && !j.contains("log-type") && c.algo != Algo::kSac) {
    c.log_type = q_log_q(c) == 1.0 ? LogType::kLog : LogType::kQLog;
  }
}

std::string config_json(const TrainConfig& c) {
  nlohmann::json j;
  j["settings"] = settings_json(c);
  j["effective"] = {{"deterministic_exploration", c.deterministic_exploration},
                    {"timeout_terminal", c.timeout_terminal},
                    {"old_term_scale", old_term_scale(c)},
                    {"q_log_q", q_log_q(c)}};
  if (!c.resume_changes.empty()) j["resume_changes"] = c.resume_changes;
  j["mdpo"] = {
      {"version", MDPO_VERSION}, {"git_commit", MDPO_GIT_COMMIT}, {"build", MDPO_BUILD_FLAGS}};
  return j.dump(2) + "\n";
}

}  // namespace mdpo::rl
