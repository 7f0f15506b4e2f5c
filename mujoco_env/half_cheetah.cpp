// HalfCheetah-v4 (Gym 0.26 half_cheetah_v4.py): a planar cat-like robot that should run forward.
//   obs (17): qpos[1:] (8), qvel (9), not clipped
//   reward: (x_after - x_before) / dt - 0.1 sum(a^2), x = qpos[0]
//   terminated: never (only the time limit, 1000)
//   reset: qpos0 + U(+-0.1), then qvel 0.1 N(0, 1)
#include <algorithm>
#include "mujoco_env/mujoco_base.hpp"
#include "mujoco_env/tasks.hpp"

namespace mdpo::env {

namespace {

constexpr double kForwardWeight = 1.0, kCtrlCostWeight = 0.1, kNoise = 0.1;

class HalfCheetah final : public MujocoEnv {
 public:
  HalfCheetah()
      : MujocoEnv({"HalfCheetah-v4", "half_cheetah.xml", 5, 1000, "track"},
                  embedded_model("half_cheetah.xml"), 17) {}

  StepResult evaluate(const double* action, double x_before) override {
    StepResult r;
    r.terms.forward = kForwardWeight * (data()->qpos[0] - x_before) / dt();
    r.terms.ctrl_cost = ctrl_cost(action, model()->nu, kCtrlCostWeight);
    r.reward = r.terms.sum();
    return r;
  }

 protected:
  void reset_noise(double* qpos, double* qvel) override {
    add_uniform_normal_noise(qpos, qvel, kNoise);
  }

  void observe(std::vector<double>& obs) override {
    positions_and_velocities(model(), data(), obs, 1);
  }
};

}  // namespace

std::unique_ptr<Env> make_half_cheetah_v4(const EnvOptions& options) {
  require_no_options("HalfCheetah-v4", options);
  return std::make_unique<HalfCheetah>();
}

}  // namespace mdpo::env
