// The state of one training run and its two halves: the loop (rl/trainer.cpp) and the
// run's files: start, restart, checkpoint, resume and the final policy
// (rl/trainer_checkpoint.cpp). Internal to rl/; rl/trainer.hpp is the interface.
#pragma once

#include <array>
#include <chrono>
#include <fstream>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "rl/counters.hpp"
#include "rl/replay_buffer.hpp"
#include "rl/run_files.hpp"
#include "rl/trainer.hpp"

namespace mdpo::rl::detail {

class Trainer {
 public:
  Trainer(const TrainConfig& c, std::ostream& log, const TrainHooks& hooks);
  TrainResult run();

 private:
  // The loop (trainer.cpp).
  void env_step();
  void update();
  void stop_if_not_finite(const UpdateMetrics& m) const;
  std::string kept_checkpoint() const;  // what a stopped run says of its last checkpoint
  double elapsed() const;
  void log_row();
  void progress_line(const ProgressRow& row);
  static double mean(const std::vector<double>& v);
  void evaluation();
  bool reached_return() const;
  bool told(bool evaluated);  // hooks_.on_progress; false: stop here

  // The run's files (trainer_checkpoint.cpp).
  // Starts the run's files, starts again a run stopped before its first checkpoint, or resumes.
  void begin();
  // The last checkpoint and policy.bin of a finished run.
  void save_final();
  void remove_stale_temporaries();
  std::array<std::pair<const char*, nn::Rng*>, 3> rngs();
  void checkpoint();
  void resume();

  TrainConfig c_;
  std::ostream& log_;
  const TrainHooks& hooks_;  // the caller's, alive for the whole run
  std::unique_ptr<env::Env> env_, eval_env_;
  std::unique_ptr<Agent> agent_;
  ReplayBuffer buffer_;
  nn::Rng explore_, replay_, noise_;
  RunFiles files_;
  Counters k_;
  std::vector<double> obs_, last_eval_;
  Batch<float> batch_;
  Matrix<float> obs_row_, action_, act_eps_, eps_, eps_next_;
  std::vector<double> env_action_;
  double elapsed_before_ = 0;
  std::chrono::steady_clock::time_point started_;
  std::int64_t last_log_step_ = 0;
  std::int64_t last_checkpoint_step_ = -1;  // -1: none yet
  Probe probe_;                             // --probe-steps: RUN/probe.csv
  std::ofstream probe_out_;
  double last_log_time_ = 0;
};

}  // namespace mdpo::rl::detail
