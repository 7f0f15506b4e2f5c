// libFuzzer target: `mdpo train` arguments (rl::parse_train_args, then rl::finalize), the
// input split at newlines into arguments. Bad input must end in a UsageError (or, for an
// unknown task, invalid_argument); --config is dropped (the config fuzzer covers files).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rl/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args;
  std::stringstream in(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(in, line);) {
    if (line.find("config") != std::string::npos) return 0;  // no files from here
    args.push_back(line);
  }
  try {
    mdpo::rl::TrainConfig c = mdpo::rl::parse_train_args(args);
    mdpo::rl::finalize(c);
    (void)mdpo::rl::config_json(c);
    (void)mdpo::rl::warnings(c);
  } catch (const mdpo::rl::UsageError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
