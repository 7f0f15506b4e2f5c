// libFuzzer target: nn::TensorArchive::parse on arbitrary bytes, then every accessor on whatever
// it accepted, then a policy file's metadata (rl::read_policy_meta). Anything but a FormatError
// (a crash, a leak, a hang, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "nn/archive.hpp"
#include "rl/run_files.hpp"

using mdpo::nn::FormatError;
using mdpo::nn::TensorArchive;

template <class T>
void read(const TensorArchive& a, const std::string& name, mdpo::ad::Index rows,
          mdpo::ad::Index cols) {
  try {
    a.check_finite<T>(name, rows, cols);
    mdpo::ad::Matrix<T> m(rows, cols);
    a.get<T>(name, m);
  } catch (const FormatError&) {
  }
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  TensorArchive a;
  try {
    a = TensorArchive::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const FormatError&) {
    return 0;
  }
  for (const std::string& name : a.names()) {
    const auto [rows, cols] = a.shape(name);
    if (rows * cols <= (1 << 20)) {  // parse checked the bytes exist; keep copies small
      read<float>(a, name, rows, cols);
      read<double>(a, name, rows, cols);
    }
    try {
      a.get_int(name);
    } catch (const FormatError&) {
    }
    try {
      a.get_string(name);
    } catch (const FormatError&) {
    }
  }
  try {
    mdpo::rl::PolicyConfig pc;
    std::string env_id;
    mdpo::rl::read_policy_meta(a, pc, env_id);
  } catch (const FormatError&) {
  }
  // What parse accepted serializes back to bytes that parse again to the same archive.
  const std::string bytes = a.serialize();
  if (TensorArchive::parse(bytes, "fuzz again").serialize() != bytes) __builtin_trap();
  return 0;
}
