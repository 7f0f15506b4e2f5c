// Walker2d-v4 (Gym 0.26 walker2d_v4.py): a planar biped that should walk forward.
//   obs (17): qpos[1:] (8), clip(qvel, -10, 10) (9)
//   reward: (x_after - x_before) / dt + 1 - 1e-3 sum(a^2); the 1 is also paid on the
//           terminating step (v4, terminate_when_unhealthy)
//   healthy: 0.8 < z < 2 and -1 < angle < 1 (strict), after the step; terminated = !healthy
//   reset: qpos0 + U(+-0.005) on every coordinate, then qvel U(+-0.005)
#include "mujoco_env/mujoco_base.hpp"
#include "mujoco_env/tasks.hpp"

namespace mdpo::env {

namespace {

constexpr double kForwardWeight = 1.0, kHealthyReward = 1.0, kCtrlCostWeight = 1e-3;
constexpr double kNoise = 5e-3;
constexpr double kZMin = 0.8, kZMax = 2.0, kAngleMin = -1.0, kAngleMax = 1.0;

class Walker2d final : public MujocoEnv {
 public:
  Walker2d()
      : MujocoEnv({"Walker2d-v4", "walker2d.xml", 4, 1000, "track"}, embedded_model("walker2d.xml"),
                  17) {}

  StepResult evaluate(const double* action, double x_before) override {
    const double* qpos = data()->qpos;
    const bool healthy =
        kZMin < qpos[1] && qpos[1] < kZMax && kAngleMin < qpos[2] && qpos[2] < kAngleMax;
    StepResult r;
    r.terms.forward = kForwardWeight * (qpos[0] - x_before) / dt();
    r.terms.healthy = kHealthyReward;
    r.terms.ctrl_cost = ctrl_cost(action, model()->nu, kCtrlCostWeight);
    r.reward = r.terms.sum();
    r.terminated = !healthy;
    return r;
  }

 protected:
  void reset_noise(double* qpos, double* qvel) override { add_uniform_noise(qpos, qvel, kNoise); }

  void observe(std::vector<double>& obs) override {
    positions_and_velocities(model(), data(), obs, 1, 10.0);
  }
};

}  // namespace

std::unique_ptr<Env> make_walker2d_v4(const EnvOptions& options) {
  require_no_options("Walker2d-v4", options);
  return std::make_unique<Walker2d>();
}

}  // namespace mdpo::env
