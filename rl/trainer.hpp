// The training loop: warm-up, one gradient step per env step, evaluation on a separate env,
// progress.csv and eval.csv, atomic checkpoints, exact resume, and a final policy file.
#pragma once

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "mujoco_env/env.hpp"
#include "rl/agent.hpp"
#include "rl/config.hpp"
#include "rl/evaluate.hpp"

namespace mdpo::rl {

struct TrainResult {
  std::string run_dir;
  std::vector<double> last_eval;  // the returns of the last evaluation
  bool interrupted = false;       // stopped by SIGINT/SIGTERM after writing a checkpoint
  bool paused = false;            // stopped at --pause-at after writing a checkpoint
  std::int64_t step = 0;          // the env step it stopped at
  int signal = 0;                 // which one
};

// A loss or coefficient turned NaN or infinite: the run stopped, its last checkpoint intact.
// Deterministic (the same binary diverges the same way from the same checkpoint), so mdpo exits
// with status 2, which scripts/sweep does not retry.
class Diverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// c must have been through finalize(). Progress goes to `log`.
TrainResult train(const TrainConfig& c, std::ostream& log);

}  // namespace mdpo::rl
