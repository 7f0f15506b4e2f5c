// libFuzzer target: a --config JSON file's text (rl::apply_config_json), then the checks of a
// run's settings (rl::finalize) and config.json's writer on what they accepted. Bad input must
// end in a UsageError (the one line mdpo prints) or, for an unknown task, invalid_argument.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "rl/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mdpo::rl::TrainConfig c;
  try {
    mdpo::rl::apply_config_json(std::string(reinterpret_cast<const char*>(data), size), "fuzz", c);
    mdpo::rl::finalize(c);
    (void)mdpo::rl::config_json(c);
  } catch (const mdpo::rl::UsageError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
