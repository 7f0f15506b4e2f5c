#include "mujoco_env/env.hpp"

#include <stdexcept>

#include "mujoco_env/tasks.hpp"

namespace mdpo::env {

namespace {

struct Entry {
  const char* id;
  std::unique_ptr<Env> (*make)(const EnvOptions&);
};

const Entry kTasks[] = {
    {"Walker2d-v4", make_walker2d_v4},
    {"Hopper-v4", make_hopper_v4},
    {"HalfCheetah-v4", make_half_cheetah_v4},
    {"Ant-v4", make_ant_v4},
    {"Humanoid-v4", make_humanoid_v4},
    {"Swimmer-v4", make_swimmer_v4},
    {"InvertedPendulum-v4", make_inverted_pendulum_v4},
    {"InvertedDoublePendulum-v4", make_inverted_double_pendulum_v4},
    {"Reacher-v4", make_reacher_v4},
};

// "key=value,key=value" -> options; an entry without '=' or with an empty key throws.
EnvOptions parse_options(const std::string& id, const std::string& text) {
  EnvOptions options;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw std::invalid_argument(id + ": option '" + item + "' is not key=value");
    }
    options[item.substr(0, eq)] = item.substr(eq + 1);
    start = end + 1;
  }
  return options;
}

}  // namespace

void require_no_options(const std::string& id, const EnvOptions& options) {
  if (!options.empty()) {
    throw std::invalid_argument(id + ": unknown option '" + options.begin()->first + "'");
  }
}

bool take_bool_option(const std::string& id, EnvOptions& options, const std::string& key,
                      bool fallback) {
  auto it = options.find(key);
  if (it == options.end()) return fallback;
  const std::string v = it->second;
  options.erase(it);
  if (v == "true") return true;
  if (v == "false") return false;
  throw std::invalid_argument(id + ": option " + key + " must be true or false, got '" + v + "'");
}

std::vector<std::string> env_ids() {
  std::vector<std::string> ids;
  for (const Entry& e : kTasks) ids.push_back(e.id);
  return ids;
}

std::unique_ptr<Env> make_env(const std::string& spec) {
  const std::size_t colon = spec.find(':');
  const std::string id = spec.substr(0, colon);
  for (const Entry& e : kTasks) {
    if (id == e.id) {
      return e.make(colon == std::string::npos ? EnvOptions{}
                                               : parse_options(id, spec.substr(colon + 1)));
    }
  }
  std::string known;
  for (const Entry& e : kTasks) known += std::string(known.empty() ? "" : ", ") + e.id;
  throw std::invalid_argument("unknown environment '" + id + "' (known: " + known + ")");
}

}  // namespace mdpo::env
