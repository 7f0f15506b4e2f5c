// Reacher-v4 (Gym 0.26 reacher_v4.py): move a two-link arm's fingertip to a random target.
//   obs (11): cos(qpos[:2]), sin(qpos[:2]), qpos[2:] (the target's xy), qvel[:2],
//        xpos[fingertip] - xpos[target] (3)
//   reward: -|xpos[fingertip] - xpos[target]| - sum(a^2), the distance read BEFORE the step
//           (v4: Gym computes it before do_simulation)
//   terminated: never; time limit 50
//   reset: qpos = qpos0 + U(+-0.1) (4 draws); the goal U(+-0.2)^2, drawn again until its norm
//          is below 0.2, into qpos[2:]; qvel = U(+-0.005) (4 draws), the target's set to 0
#include <algorithm>
#include <cmath>

#include "mujoco_env/mujoco_base.hpp"
#include "mujoco_env/tasks.hpp"

namespace mdpo::env {

namespace {

constexpr double kNoise = 0.1, kGoalBound = 0.2, kVelNoise = 0.005, kCtrlCostWeight = 1.0;

class Reacher final : public MujocoEnv {
 public:
  Reacher()
      : MujocoEnv({"Reacher-v4", "reacher.xml", 2, 50, "fixed"}, embedded_model("reacher.xml"), 11),
        fingertip_(mj_name2id(model(), mjOBJ_BODY, "fingertip")),
        target_(mj_name2id(model(), mjOBJ_BODY, "target")) {}

  double pre_step() const override {
    const double* f = data()->xpos + 3 * fingertip_;
    const double* t = data()->xpos + 3 * target_;
    return std::sqrt((f[0] - t[0]) * (f[0] - t[0]) + (f[1] - t[1]) * (f[1] - t[1]) +
                     (f[2] - t[2]) * (f[2] - t[2]));
  }

  StepResult evaluate(const double* action, double distance_before) override {
    StepResult r;
    r.terms.distance_cost = distance_before;
    r.terms.ctrl_cost = ctrl_cost(action, model()->nu, kCtrlCostWeight);
    r.reward = r.terms.sum();
    return r;
  }

 protected:
  void reset_noise(double* qpos, double* qvel) override {
    for (int i = 0; i < model()->nq; ++i) qpos[i] += uniform(-kNoise, kNoise);
    double gx = 0, gy = 0;
    do {
      gx = uniform(-kGoalBound, kGoalBound);
      gy = uniform(-kGoalBound, kGoalBound);
    } while (std::sqrt(gx * gx + gy * gy) >= kGoalBound);
    qpos[2] = gx;
    qpos[3] = gy;
    for (int i = 0; i < model()->nv; ++i) qvel[i] += uniform(-kVelNoise, kVelNoise);
    qvel[2] = qvel[3] = 0;
  }

  void observe(std::vector<double>& obs) override {
    const mjData* d = data();
    double* out = obs.data();
    for (int i = 0; i < 2; ++i) *out++ = std::cos(d->qpos[i]);
    for (int i = 0; i < 2; ++i) *out++ = std::sin(d->qpos[i]);
    *out++ = d->qpos[2];
    *out++ = d->qpos[3];
    *out++ = d->qvel[0];
    *out++ = d->qvel[1];
    for (int k = 0; k < 3; ++k) *out++ = d->xpos[3 * fingertip_ + k] - d->xpos[3 * target_ + k];
  }

 private:
  int fingertip_, target_;
};

}  // namespace

std::unique_ptr<Env> make_reacher_v4(const EnvOptions& options) {
  require_no_options("Reacher-v4", options);
  return std::make_unique<Reacher>();
}

}  // namespace mdpo::env
