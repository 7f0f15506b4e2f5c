// Deterministic evaluation: a policy's episodes on an env, and `mdpo eval` of a saved policy;
// the env side of a policy's action.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mujoco_env/env.hpp"
#include "rl/agent.hpp"

namespace mdpo::rl {

// Called after each reset (step 0) and each step of an evaluation, with the episode, its step
// and its return so far; it may look at the env (render it), not change it.
using StepObserver = std::function<void(int episode, int step, double ret)>;

// Runs `episodes` deterministic episodes; the first reset uses `seed`.
std::vector<double> evaluate(Agent& agent, env::Env& env, int episodes, std::uint64_t seed,
                             const StepObserver& observe = {});
std::vector<double> evaluate_policy(TanhGaussianPolicy<float>& policy, env::Env& env, int episodes,
                                    std::uint64_t seed, const StepObserver& observe = {});

// `mdpo eval`: the policy of a run folder (policy.bin, else its checkpoint) or of a file, on
// `episodes` deterministic episodes, recorded into `video`'s files if it names any. Returns each
// episode's return.
struct VideoOptions;
std::vector<double> evaluate_saved_policy(const std::string& path, int episodes, std::uint64_t seed,
                                          const VideoOptions* video = nullptr);

// A saved policy (a run folder's policy.bin, else its checkpoint, or a file) with the id of its
// task; FormatError for a bad file or a policy whose sizes do not fit its task.
struct SavedPolicy {
  TanhGaussianPolicy<float> policy;
  std::string env_id;
};
// check_env: the policy's sizes must fit its built-in task (false for a policy trained on a
// caller's own env, which has no built-in task).
SavedPolicy load_saved_policy(const std::string& path, bool check_env = true);
// The policy of `from` (a run folder, its policy.bin or checkpoint.bin) alone, as a policy file
// at `to` (atomic): what `mdpo eval` and load_saved_policy read.
void save_policy_file(const std::string& from, const std::string& to);

// A policy's action in [-1, 1] as the env's action in [low, high].
void to_env_action(const env::Env& e, const Matrix<float>& a, std::vector<double>& out);
// An observation as a 1-row float matrix (sized already).
void to_row(const std::vector<double>& v, Matrix<float>& row);

}  // namespace mdpo::rl
