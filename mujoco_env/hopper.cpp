// Hopper-v4 (Gym 0.26 hopper_v4.py): a planar one-legged robot that should hop forward.
//   obs (11): qpos[1:] (5), clip(qvel, -10, 10) (6)
//   reward: (x_after - x_before) / dt + 1 - 1e-3 sum(a^2); the 1 is also paid on the
//           terminating step (v4)
//   healthy: every entry of concat(qpos, qvel)[2:] in (-100, 100), z > 0.7 and
//            -0.2 < angle < 0.2 (strict), after the step; terminated = !healthy
//   reset: qpos0 + U(+-0.005), then qvel U(+-0.005)
#include <cmath>

#include "mujoco_env/mujoco_base.hpp"
#include "mujoco_env/tasks.hpp"

namespace mdpo::env {

namespace {

constexpr double kForwardWeight = 1.0, kHealthyReward = 1.0, kCtrlCostWeight = 1e-3;
constexpr double kNoise = 5e-3;
constexpr double kStateBound = 100.0, kZMin = 0.7, kAngleBound = 0.2;

class Hopper final : public MujocoEnv {
 public:
  Hopper()
      : MujocoEnv({"Hopper-v4", "hopper.xml", 4, 1000, "track"}, embedded_model("hopper.xml"), 11) {
  }

  StepResult evaluate(const double* action, double x_before) override {
    StepResult r;
    r.terms.forward = kForwardWeight * (data()->qpos[0] - x_before) / dt();
    r.terms.healthy = kHealthyReward;
    r.terms.ctrl_cost = ctrl_cost(action, model()->nu, kCtrlCostWeight);
    r.reward = r.terms.sum();
    r.terminated = !healthy();
    return r;
  }

 protected:
  void reset_noise(double* qpos, double* qvel) override { add_uniform_noise(qpos, qvel, kNoise); }

  void observe(std::vector<double>& obs) override {
    positions_and_velocities(model(), data(), obs, 1, 10.0);
  }

  bool healthy() const {
    const mjModel* m = model();
    const mjData* d = data();
    auto in_bounds = [](double s) { return -kStateBound < s && s < kStateBound; };  // NaN fails
    for (int i = 2; i < m->nq; ++i) {
      if (!in_bounds(d->qpos[i])) return false;
    }
    for (int i = 0; i < m->nv; ++i) {
      if (!in_bounds(d->qvel[i])) return false;
    }
    return kZMin < d->qpos[1] && -kAngleBound < d->qpos[2] && d->qpos[2] < kAngleBound;
  }
};

}  // namespace

std::unique_ptr<Env> make_hopper_v4(const EnvOptions& options) {
  require_no_options("Hopper-v4", options);
  return std::make_unique<Hopper>();
}

}  // namespace mdpo::env
