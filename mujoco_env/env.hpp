// The environment interface every task implements, with Gym's v4 semantics: reset(seed) gives
// the first observation, step(action) the next one with the reward, its components, and
// `terminated` (a true terminal state) apart from `truncated` (the time limit).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mdpo::env {

// The terms of a reward: reward = forward + healthy - ctrl_cost - contact_cost - distance_cost
// - velocity_cost, each task using some of them.
struct RewardTerms {
  double forward = 0;        // forward progress, (x_after - x_before) / dt times its weight
  double healthy = 0;        // the alive bonus
  double ctrl_cost = 0;      // weight * sum(action^2)
  double contact_cost = 0;   // Ant with contact forces: weight * sum(clip(cfrc_ext)^2)
  double distance_cost = 0;  // Reacher: |fingertip - target|; InvertedDoublePendulum: tip offset
  double velocity_cost = 0;  // InvertedDoublePendulum: its joint-velocity penalty
  double sum() const {
    return forward + healthy - ctrl_cost - contact_cost - distance_cost - velocity_cost;
  }
};

struct StepResult {
  double reward = 0;
  bool terminated = false;  // the state is terminal: no bootstrapping
  bool truncated = false;   // the time limit was reached: bootstrap through the observation
  bool unstable = false;    // MuJoCo flagged a bad qpos/qvel/qacc during the step and reset
  RewardTerms terms;
};

// Everything needed to resume an episode exactly.
struct EnvState {
  std::vector<double> qpos, qvel, act, ctrl, qacc_warmstart;
  double time = 0;
  int steps = 0;    // steps of the current episode
  std::string rng;  // the reset-noise generator, serialized
  // What the state's fields cannot give back: the observation and the task's pre-step quantity
  // read the derived quantities (xpos, cfrc_ext, ...) of the last mj_step's final stage, which
  // an mj_forward on restore would replace by those of the state itself.
  std::vector<double> obs;
  double before = 0;
};

class Env {
 public:
  virtual ~Env() = default;

  virtual const std::string& id() const = 0;
  virtual int obs_dim() const = 0;
  virtual int act_dim() const = 0;
  virtual const std::vector<double>& action_low() const = 0;
  virtual const std::vector<double>& action_high() const = 0;
  virtual double dt() const = 0;
  virtual int time_limit() const = 0;

  // A seed reseeds the reset noise; without one, the noise stream goes on (as Gym's reset()).
  virtual const std::vector<double>& reset(std::optional<std::uint64_t> seed = std::nullopt) = 0;
  // action: act_dim values; every one must be finite. The observation after it is obs().
  virtual StepResult step(const double* action) = 0;
  virtual const std::vector<double>& obs() const = 0;

  virtual EnvState capture() const = 0;
  virtual void restore(const EnvState& state) = 0;
};

// Creates a task by its Gym id ("Walker2d-v4", ...), options after a colon
// ("Ant-v4:use_contact_forces=true"); an unknown id lists the known ones.
std::unique_ptr<Env> make_env(const std::string& spec);
std::vector<std::string> env_ids();

}  // namespace mdpo::env
