// The flag table of `mdpo train` (defined in config_flags.cpp), shared by the parser (config.cpp)
// and the checks (config_checks.cpp): each flag's name, help, and how it reads and prints itself,
// and the value readers every flag uses. Internal to rl/.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "rl/config.hpp"

namespace mdpo::rl::detail {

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

const std::vector<Flag>& flags();
// The flag named `name`, or a UsageError naming it.
const Flag& find_flag(const std::string& name);

[[noreturn]] void bad_value(const std::string& flag, const std::string& what, const std::string& v);
std::int64_t to_int(const std::string& flag, const std::string& v);
double to_double(const std::string& flag, const std::string& v);
// The shortest decimal form that reads back as the same double.
std::string fmt(double v);
// "auto", "auto:0.25" or a number.
Coefficient parse_coef(const std::string& flag, const std::string& v);
// --lambda when not given: fixed at 0.2 for mdpo, learned for mdpo-auto.
Coefficient default_lambda(Algo a);

}  // namespace mdpo::rl::detail
