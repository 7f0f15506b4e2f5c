// InvertedDoublePendulum-v4 (Gym 0.26 inverted_double_pendulum_v4.py): balance two poles on a
// cart.
//   obs (11): qpos[0], sin(qpos[1:]) (2), cos(qpos[1:]) (2), clip(qvel, -10, 10) (3),
//        clip(qfrc_constraint, -10, 10) (3)
//   reward: 10 - (0.01 x^2 + (y - 2)^2) - (1e-3 v1^2 + 5e-3 v2^2), (x, _, y) = site_xpos of
//           "tip" after the step (one mj_step behind qpos, as in Gym), v = qvel[1:]; the 10 is
//           also paid on the terminating step (v4)
//   terminated: y <= 1
//   reset: qpos0 + U(+-0.1), then qvel 0.1 N(0, 1)
#include <algorithm>
#include <cmath>

#include "mujoco_env/mujoco_base.hpp"
#include "mujoco_env/tasks.hpp"

namespace mdpo::env {

namespace {

constexpr double kAliveBonus = 10.0, kNoise = 0.1, kTipMinY = 1.0;

class InvertedDoublePendulum final : public MujocoEnv {
 public:
  InvertedDoublePendulum()
      : MujocoEnv({"InvertedDoublePendulum-v4", "inverted_double_pendulum.xml", 5, 1000, "fixed"},
                  embedded_model("inverted_double_pendulum.xml"), 11),
        tip_(mj_name2id(model(), mjOBJ_SITE, "tip")) {}

  StepResult evaluate(const double*, double) override {
    const double x = data()->site_xpos[3 * tip_], y = data()->site_xpos[3 * tip_ + 2];
    const double v1 = data()->qvel[1], v2 = data()->qvel[2];
    StepResult r;
    r.terms.healthy = kAliveBonus;
    r.terms.distance_cost = 0.01 * x * x + (y - 2) * (y - 2);
    r.terms.velocity_cost = 1e-3 * v1 * v1 + 5e-3 * v2 * v2;
    r.reward = r.terms.sum();
    r.terminated = y <= kTipMinY;
    return r;
  }

 protected:
  void reset_noise(double* qpos, double* qvel) override {
    add_uniform_normal_noise(qpos, qvel, kNoise);
  }

  void observe(std::vector<double>& obs) override {
    const mjData* d = data();
    double* out = obs.data();
    *out++ = d->qpos[0];
    for (int i = 1; i < 3; ++i) *out++ = std::sin(d->qpos[i]);
    for (int i = 1; i < 3; ++i) *out++ = std::cos(d->qpos[i]);
    out = copy_clipped(d->qvel, 3, -10.0, 10.0, out);
    copy_clipped(d->qfrc_constraint, 3, -10.0, 10.0, out);
  }

 private:
  int tip_;
};

}  // namespace

std::unique_ptr<Env> make_inverted_double_pendulum_v4(const EnvOptions& options) {
  require_no_options("InvertedDoublePendulum-v4", options);
  return std::make_unique<InvertedDoublePendulum>();
}

}  // namespace mdpo::env
