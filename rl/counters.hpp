// What the training loop counts (apart from the agent, the buffer and the envs), with the one
// save/load pair that checkpoints it: each field a named entry of the archive, so adding one is
// one line in each of the lists below.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "nn/archive.hpp"
#include "nn/random.hpp"
#include "rl/agent.hpp"

namespace mdpo::rl {

struct Counters {
  std::int64_t step = 0, episodes = 0, updates = 0, evals = 0;
  double episode_return = 0;  // of the episode in progress
  std::int64_t episode_length = 0;
  // The current progress.csv window.
  double win_return_sum = 0, win_length_sum = 0, win_last_return = NAN;
  std::int64_t win_episodes = 0, win_updates = 0;
  UpdateMetrics win_metrics;  // sums
  // The window's diagnostics cover its updates from this one on: 0, or, resumed from an older
  // binary's checkpoint that had none, the updates the window had then. Not saved.
  std::int64_t win_diagnostics_from = 0;

  void save(nn::TensorArchive& a) const;
  // Reads every entry; FormatError if one is missing, not finite where it must be, or out of
  // range (within `total_timesteps` steps, evaluations every `eval_freq`). Changes nothing then.
  void load(const nn::TensorArchive& a, std::int64_t total_timesteps, std::int64_t eval_freq);
};

// A random stream's state as four named integers (prefix.0 .. prefix.3).
void save_rng(nn::TensorArchive& a, const std::string& prefix, const nn::Rng& rng);
nn::Rng::State load_rng(const nn::TensorArchive& a, const std::string& prefix);

}  // namespace mdpo::rl
