// A Python object with Gymnasium's API (reset, step, Box spaces) as an mdpo::env::Env, so that
// the C++ trainer steps a user's own environment. Every call into the object takes the GIL,
// which the trainer otherwise runs without; what it returns is checked (shapes, finite values)
// and a wrong one is a ValueError naming it.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "mujoco_env/env.hpp"

namespace mdpo::python {

class ObjectEnv : public env::Env {
 public:
  // Reads the spaces now: observation_space.shape (1-D) and action_space.low/high.
  ObjectEnv(pybind11::object env, std::string id);
  ~ObjectEnv() override;
  ObjectEnv(const ObjectEnv&) = delete;
  ObjectEnv& operator=(const ObjectEnv&) = delete;

  const std::string& id() const override { return id_; }
  int obs_dim() const override { return obs_dim_; }
  int act_dim() const override { return static_cast<int>(low_.size()); }
  const std::vector<double>& action_low() const override { return low_; }
  const std::vector<double>& action_high() const override { return high_; }
  double dt() const override { return dt_; }
  int time_limit() const override { return time_limit_; }
  const std::vector<double>& reset(std::optional<std::uint64_t> seed) override;
  env::StepResult step(const double* action) override;
  const std::vector<double>& obs() const override { return obs_; }
  // The object itself, pickled, with the observation: a checkpoint resumes its episode on the
  // unpickled copy. An object that cannot be pickled checkpoints without it, and its run
  // cannot be resumed (restore says so).
  env::EnvState capture() const override;
  void restore(const env::EnvState& state) override;

 private:
  void set_obs(pybind11::handle o, const char* from);

  pybind11::object env_;
  std::string id_;
  int obs_dim_ = 0, time_limit_ = 0, steps_ = 0;
  double dt_ = 0.05;
  std::vector<double> low_, high_, obs_;
  std::vector<double> action_;  // reused: the action handed to step()
};

}  // namespace mdpo::python
