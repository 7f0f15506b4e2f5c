// The training loop: warm-up, one gradient step per env step, evaluation on a separate env,
// progress.csv and eval.csv, atomic checkpoints, exact resume, and a final policy file.
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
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
  bool stopped = false;           // stopped by TrainHooks::on_progress after a checkpoint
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

// Where a run stands, for TrainHooks::on_progress.
struct TrainProgress {
  std::int64_t step = 0, episodes = 0, updates = 0;
  bool evaluated = false;         // called after an evaluation, else after a progress row
  std::vector<double> last_eval;  // the returns of the last evaluation (empty before one)
};

// What a caller adds to a run (the Python module does): environments of its own, and a
// function told of its progress.
struct TrainHooks {
  // Makes the training env, and, called a second time, the evaluation env; unset:
  // env::make_env(c.env). Both must have the sizes and bounds of one task.
  std::function<std::unique_ptr<env::Env>()> make_env;
  // Called after each progress row (--log-freq) and each evaluation; false stops the run at
  // that step with a checkpoint (TrainResult::stopped), which --resume continues.
  std::function<bool(const TrainProgress&)> on_progress;
};

// c must have been through finalize(). Progress goes to `log`.
TrainResult train(const TrainConfig& c, std::ostream& log, const TrainHooks& hooks = {});

}  // namespace mdpo::rl
