// InvertedPendulum-v4 (Gym 0.26 inverted_pendulum_v4.py): keep a pole upright on a cart.
//   obs (4): qpos (cart position, pole angle), qvel
//   action: 1 in [-3, 3]
//   reward: 1 per step, the terminating step included (v4)
//   terminated: any observation not finite, or |pole angle| > 0.2
//   reset: qpos0 + U(+-0.01), then qvel U(+-0.01)
#include <cmath>

#include "mujoco_env/mujoco_base.hpp"
#include "mujoco_env/tasks.hpp"

namespace mdpo::env {

namespace {

constexpr double kNoise = 0.01, kAngleBound = 0.2;

class InvertedPendulum final : public MujocoEnv {
 public:
  InvertedPendulum()
      : MujocoEnv({"InvertedPendulum-v4", "inverted_pendulum.xml", 2, 1000, "fixed"},
                  embedded_model("inverted_pendulum.xml"), 4) {}

  StepResult evaluate(const double*, double) override {
    bool finite = true;
    for (double v : obs()) finite = finite && std::isfinite(v);
    StepResult r;
    r.terms.healthy = 1.0;
    r.reward = 1.0;
    r.terminated = !finite || std::abs(data()->qpos[1]) > kAngleBound;
    return r;
  }

 protected:
  void reset_noise(double* qpos, double* qvel) override { add_uniform_noise(qpos, qvel, kNoise); }

  void observe(std::vector<double>& obs) override {
    obs[0] = data()->qpos[0];
    obs[1] = data()->qpos[1];
    obs[2] = data()->qvel[0];
    obs[3] = data()->qvel[1];
  }
};

}  // namespace

std::unique_ptr<Env> make_inverted_pendulum_v4(const EnvOptions& options) {
  require_no_options("InvertedPendulum-v4", options);
  return std::make_unique<InvertedPendulum>();
}

}  // namespace mdpo::env
