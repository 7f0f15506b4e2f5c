// The MuJoCo part shared by every task: load once (the compiled model is shared by every env of
// a task), reset (mj_resetData, task noise, mj_forward), step (ctrl, frame_skip x mj_step, then
// mj_rnePostConstraint as Gym v4 does), capture and restore. A task supplies its config and
// three functions: the reset noise, the observation and the reward/termination.
#pragma once

#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "mujoco_env/env.hpp"

namespace mdpo::env {

// The MuJoCo error handler of mdpo: MuJoCo errors throw std::runtime_error instead of printing,
// waiting for a key and exiting. Installed by every MujocoEnv; idempotent.
void install_mujoco_error_handler();

// Compiles an embedded model by file name ("walker2d.xml"); the result is cached.
std::shared_ptr<const mjModel> embedded_model(const std::string& file);
// Compiles a model file from disk; a missing or broken file throws, naming it and MuJoCo's error.
std::shared_ptr<const mjModel> load_model_file(const std::string& path);

struct TaskConfig {
  std::string id;
  std::string model_file;  // embedded model
  int frame_skip = 1;
  int time_limit = 1000;
  // The model's camera videos use unless told otherwise: "track" (follows the body, as Gym v4
  // renders the locomotion tasks) or "fixed" (a still view of the whole task).
  std::string camera = "track";
};

class MujocoEnv : public Env {
 public:
  MujocoEnv(TaskConfig config, std::shared_ptr<const mjModel> model, int obs_dim);
  ~MujocoEnv() override;
  MujocoEnv(const MujocoEnv&) = delete;
  MujocoEnv& operator=(const MujocoEnv&) = delete;

  const std::string& id() const override { return config_.id; }
  int obs_dim() const override { return static_cast<int>(obs_.size()); }
  int act_dim() const override { return model_->nu; }
  const std::vector<double>& action_low() const override { return low_; }
  const std::vector<double>& action_high() const override { return high_; }
  double dt() const override { return model_->opt.timestep * config_.frame_skip; }
  int time_limit() const override { return config_.time_limit; }
  const std::string& default_camera() const { return config_.camera; }

  const std::vector<double>& reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  StepResult step(const double* action) override;
  const std::vector<double>& obs() const override { return obs_; }

  EnvState capture() const override;
  void restore(const EnvState& state) override;

  const mjModel* model() const { return model_.get(); }
  mjData* data() const { return data_; }

  // Reward and termination of the state as it is now, for the action just applied; `before` is
  // pre_step() read before the step. step() calls it; tests place states and call it directly.
  virtual StepResult evaluate(const double* action, double before) = 0;
  // The quantity the reward compares across a step, read from the data as it is before the
  // step: x = qpos[0] unless a task says otherwise (Ant: the torso's xpos, Humanoid: the mass
  // centre, Reacher: the fingertip's distance to the target).
  virtual double pre_step() const { return data_->qpos[0]; }

 protected:
  // Writes noise into qpos and qvel (which hold qpos0 and zeros), qpos first, then qvel.
  virtual void reset_noise(double* qpos, double* qvel) = 0;
  // Fills obs_ from data_ as it is after a step or reset.
  virtual void observe(std::vector<double>& obs) = 0;

  double uniform(double lo, double hi);  // the reset-noise stream
  double normal();                       // a standard normal from it (Box-Muller)
  // qpos += U(-scale, scale) on every coordinate, then qvel += U(-scale, scale): Gym's reset
  // noise for most tasks.
  void add_uniform_noise(double* qpos, double* qvel, double scale);
  // qpos += U(-scale, scale), then qvel += scale N(0, 1): HalfCheetah, Ant, InvertedDoublePendulum.
  void add_uniform_normal_noise(double* qpos, double* qvel, double scale);

 private:
  TaskConfig config_;
  std::shared_ptr<const mjModel> model_;
  mjData* data_ = nullptr;
  std::vector<double> obs_, low_, high_;
  std::mt19937_64 rng_;  // fully specified by the standard: the same numbers everywhere
  int steps_ = 0;
  std::optional<double> restored_before_;  // pre_step() as captured, for the step after restore
};

// Shared building blocks of the locomotion tasks.
double ctrl_cost(const double* action, int n, double weight);
// qpos[start:] then qvel, clipped to +-clip (no clipping by default), into obs from its start;
// returns the position after them. Walker2d and Hopper: start 1, clip 10; HalfCheetah start 1;
// Ant, Humanoid and Swimmer start 2.
double* positions_and_velocities(const mjModel* m, const mjData* d, std::vector<double>& obs,
                                 int start, double clip = HUGE_VAL);
// The mass centre's x: sum(body_mass * xipos) / sum(body_mass), Humanoid's forward measure.
double mass_centre_x(const mjModel* m, const mjData* d);
// Copies n values, each clipped to [lo, hi], to out; returns out + n.
double* copy_clipped(const double* v, int n, double lo, double hi, double* out);

}  // namespace mdpo::env
