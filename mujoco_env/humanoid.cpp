// Humanoid-v4 (Gym 0.26 humanoid_v4.py): a 3-D humanoid on a free joint that should walk forward.
//   obs (376): qpos[2:] (22), qvel (23), cinert (14 x 10), cvel (14 x 6), qfrc_actuator (23),
//        cfrc_ext (14 x 6), all bodies including the world, as mjData holds them after the step
//   action: 17 in [-0.4, 0.4]
//   reward: 1.25 (c_after - c_before) / dt + 5 - 0.1 sum(clip(a, -0.4, 0.4)^2), c = the mass
//           centre's x (sum(mass xipos) / sum(mass)); the 5 is also paid on the terminating
//           step (v4). No contact cost in v4. The control cost reads data.ctrl, which MuJoCo
//           2.2.0 (gym 0.26's pin) clamped in place: the clipped action.
//   healthy: 1.0 < qpos[2] < 2.0 (strict)
//   reset: qpos0 + U(+-0.01), then qvel U(+-0.01)
#include <algorithm>

#include "mujoco_env/mujoco_base.hpp"
#include "mujoco_env/tasks.hpp"

namespace mdpo::env {

namespace {

constexpr double kForwardWeight = 1.25, kHealthyReward = 5.0, kCtrlCostWeight = 0.1;
constexpr double kZMin = 1.0, kZMax = 2.0, kNoise = 0.01;

class Humanoid final : public MujocoEnv {
 public:
  Humanoid()
      : MujocoEnv({"Humanoid-v4", "humanoid.xml", 5, 1000, "track"}, embedded_model("humanoid.xml"),
                  376) {}

  double pre_step() const override { return mass_centre_x(model(), data()); }

  StepResult evaluate(const double* action, double c_before) override {
    const mjModel* m = model();
    double ctrl = 0;
    for (int i = 0; i < m->nu; ++i) {
      const double a =
          std::clamp(action[i], m->actuator_ctrlrange[2 * i], m->actuator_ctrlrange[2 * i + 1]);
      ctrl += a * a;
    }
    StepResult r;
    r.terms.forward = kForwardWeight * (mass_centre_x(m, data()) - c_before) / dt();
    r.terms.healthy = kHealthyReward;
    r.terms.ctrl_cost = kCtrlCostWeight * ctrl;
    r.reward = r.terms.sum();
    const double z = data()->qpos[2];
    r.terminated = !(kZMin < z && z < kZMax);
    return r;
  }

 protected:
  void reset_noise(double* qpos, double* qvel) override { add_uniform_noise(qpos, qvel, kNoise); }

  void observe(std::vector<double>& obs) override {
    const mjModel* m = model();
    const mjData* d = data();
    double* out = positions_and_velocities(m, d, obs, 2);
    out = std::copy(d->cinert, d->cinert + 10 * m->nbody, out);
    out = std::copy(d->cvel, d->cvel + 6 * m->nbody, out);
    out = std::copy(d->qfrc_actuator, d->qfrc_actuator + m->nv, out);
    std::copy(d->cfrc_ext, d->cfrc_ext + 6 * m->nbody, out);
  }
};

}  // namespace

std::unique_ptr<Env> make_humanoid_v4(const EnvOptions& options) {
  require_no_options("Humanoid-v4", options);
  return std::make_unique<Humanoid>();
}

}  // namespace mdpo::env
