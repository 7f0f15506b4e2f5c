// The training loop: warm-up, one gradient step per env step, evaluation on a separate env,
// progress.csv and eval.csv, atomic checkpoints, exact resume, and a final policy file.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "mujoco_env/env.hpp"
#include "rl/agent.hpp"
#include "rl/config.hpp"

namespace mdpo::rl {

struct TrainResult {
  std::string run_dir;
  std::vector<double> last_eval;  // the returns of the last evaluation
  bool interrupted = false;       // stopped by SIGINT/SIGTERM after writing a checkpoint
  bool paused = false;            // stopped at --pause-at after writing a checkpoint
  std::int64_t step = 0;          // the env step it stopped at
  int signal = 0;                 // which one
};

// c must have been through finalize(). Progress goes to `log`.
TrainResult train(const TrainConfig& c, std::ostream& log);

// Runs `episodes` deterministic episodes; the first reset uses `seed`.
std::vector<double> evaluate(Agent& agent, env::Env& env, int episodes, std::uint64_t seed);
std::vector<double> evaluate_policy(TanhGaussianPolicy<float>& policy, env::Env& env, int episodes,
                                    std::uint64_t seed);

// `mdpo eval`: the policy of a run folder (policy.bin, else its checkpoint) or of a file, on
// `episodes` deterministic episodes. Returns each episode's return.
std::vector<double> evaluate_saved_policy(const std::string& path, int episodes,
                                          std::uint64_t seed);

}  // namespace mdpo::rl
