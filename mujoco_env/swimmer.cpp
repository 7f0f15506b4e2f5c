// Swimmer-v4 (Gym 0.26 swimmer_v4.py): a three-link swimmer in a viscous fluid.
//   obs (8): qpos[2:] (3), qvel (5)
//   reward: (x_after - x_before) / dt - 1e-4 sum(a^2), x = qpos[0]
//   terminated: never (only the time limit, 1000)
//   reset: qpos0 + U(+-0.1), then qvel U(+-0.1)
#include <algorithm>
#include "mujoco_env/mujoco_base.hpp"
#include "mujoco_env/tasks.hpp"

namespace mdpo::env {

namespace {

constexpr double kForwardWeight = 1.0, kCtrlCostWeight = 1e-4, kNoise = 0.1;

class Swimmer final : public MujocoEnv {
 public:
  Swimmer()
      : MujocoEnv({"Swimmer-v4", "swimmer.xml", 4, 1000, "fixed"}, embedded_model("swimmer.xml"),
                  8) {}

  StepResult evaluate(const double* action, double x_before) override {
    StepResult r;
    r.terms.forward = kForwardWeight * (data()->qpos[0] - x_before) / dt();
    r.terms.ctrl_cost = ctrl_cost(action, model()->nu, kCtrlCostWeight);
    r.reward = r.terms.sum();
    return r;
  }

 protected:
  void reset_noise(double* qpos, double* qvel) override { add_uniform_noise(qpos, qvel, kNoise); }

  void observe(std::vector<double>& obs) override {
    positions_and_velocities(model(), data(), obs, 2);
  }
};

}  // namespace

std::unique_ptr<Env> make_swimmer_v4(const EnvOptions& options) {
  require_no_options("Swimmer-v4", options);
  return std::make_unique<Swimmer>();
}

}  // namespace mdpo::env
