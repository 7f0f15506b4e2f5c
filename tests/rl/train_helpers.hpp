// Small runs for the trainer's tests: a fresh folder, a CSV without its wall-clock columns, two
// runs' CSVs compared, and SAC or MDPO-Auto on InvertedPendulum-v4 in about a second.
#pragma once

#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "rl/config.hpp"

namespace mdpo::rl {

inline std::string temp_dir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("mdpo_train_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p.string();
}

// A CSV without its last `drop` columns (the wall-clock ones).
inline std::string csv_without(const std::string& path, int drop) {
  std::ifstream in(path);
  std::string line, out;
  while (std::getline(in, line)) {
    for (int k = 0; k < drop; ++k) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

// Whether run folder b wrote what run folder a wrote, wall clock aside (e.g. a resumed run
// against one never stopped).
inline void check_same_csvs(const std::string& a, const std::string& b) {
  CHECK(csv_without(a + "/progress.csv", 2) == csv_without(b + "/progress.csv", 2));
  CHECK(csv_without(a + "/eval.csv", 0) == csv_without(b + "/eval.csv", 0));
}

inline TrainConfig small(const std::string& algo, const std::string& dir, std::int64_t total,
                         const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"--algo",
                                   algo,
                                   "--env",
                                   "InvertedPendulum-v4",
                                   "--total-timesteps",
                                   std::to_string(total),
                                   "--learning-starts",
                                   "300",
                                   "--eval-freq",
                                   "400",
                                   "--eval-episodes",
                                   "2",
                                   "--log-freq",
                                   "200",
                                   "--checkpoint-freq",
                                   "700",
                                   "--hidden",
                                   "32,32",
                                   "--batch-size",
                                   "64",
                                   "--buffer-size",
                                   "5000",
                                   "--seed",
                                   "3",
                                   "--run-dir",
                                   dir};
  args.insert(args.end(), extra.begin(), extra.end());
  TrainConfig c = parse_train_args(args);
  finalize(c);
  return c;
}

inline std::ostringstream quiet;

}  // namespace mdpo::rl
