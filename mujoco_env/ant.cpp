// Ant-v4 (Gym 0.26 ant_v4.py): a four-legged robot on a free joint that should walk forward.
//   obs (27): qpos[2:] (13), qvel (14); with use_contact_forces=true (111) also
//        clip(cfrc_ext, -1, 1) of all 14 bodies (84)
//   reward: (x_after - x_before) / dt + 1 - 0.5 sum(a^2) [- 5e-4 sum(clip(cfrc_ext)^2) with
//           contact forces], x = the torso's xpos (read before and after the step, so one
//           mj_step behind qpos, as in Gym); the 1 is also paid on the terminating step (v4)
//   healthy: every entry of concat(qpos, qvel) finite and 0.2 <= qpos[2] <= 1.0 (inclusive)
//   reset: qpos0 + U(+-0.1), then qvel 0.1 N(0, 1)
#include <cmath>

#include "mujoco_env/mujoco_base.hpp"
#include "mujoco_env/tasks.hpp"

namespace mdpo::env {

namespace {

constexpr double kForwardWeight = 1.0, kHealthyReward = 1.0, kCtrlCostWeight = 0.5;
constexpr double kContactCostWeight = 5e-4, kContactForceBound = 1.0;
constexpr double kZMin = 0.2, kZMax = 1.0, kNoise = 0.1;
constexpr int kObsWithoutContacts = 27, kObsWithContacts = 111;

class Ant final : public MujocoEnv {
 public:
  explicit Ant(bool contact_forces)
      : MujocoEnv({"Ant-v4", "ant.xml", 5, 1000, "track"}, embedded_model("ant.xml"),
                  contact_forces ? kObsWithContacts : kObsWithoutContacts),
        contact_forces_(contact_forces),
        torso_(mj_name2id(model(), mjOBJ_BODY, "torso")) {}

  StepResult evaluate(const double* action, double x_before) override {
    const mjModel* m = model();
    const mjData* d = data();
    bool finite = true;
    for (int i = 0; i < m->nq; ++i) finite = finite && std::isfinite(d->qpos[i]);
    for (int i = 0; i < m->nv; ++i) finite = finite && std::isfinite(d->qvel[i]);
    StepResult r;
    r.terms.forward = kForwardWeight * (d->xpos[3 * torso_] - x_before) / dt();
    r.terms.healthy = kHealthyReward;
    r.terms.ctrl_cost = ctrl_cost(action, m->nu, kCtrlCostWeight);
    if (contact_forces_) {  // the clipped forces are the observation's tail (observe ran first)
      double s = 0;
      for (auto f = obs().begin() + kObsWithoutContacts; f != obs().end(); ++f) s += *f * *f;
      r.terms.contact_cost = kContactCostWeight * s;
    }
    r.reward = r.terms.sum();
    r.terminated = !(finite && kZMin <= d->qpos[2] && d->qpos[2] <= kZMax);
    return r;
  }

 protected:
  void reset_noise(double* qpos, double* qvel) override {
    add_uniform_normal_noise(qpos, qvel, kNoise);
  }

  void observe(std::vector<double>& obs) override {
    const mjModel* m = model();
    const mjData* d = data();
    double* out = positions_and_velocities(m, d, obs, 2);
    if (contact_forces_) {
      copy_clipped(d->cfrc_ext, 6 * m->nbody, -kContactForceBound, kContactForceBound, out);
    }
  }

  double pre_step() const override { return data()->xpos[3 * torso_]; }

 private:
  bool contact_forces_;
  int torso_;
};

}  // namespace

std::unique_ptr<Env> make_ant_v4(const EnvOptions& options) {
  EnvOptions rest = options;
  const bool contact_forces = take_bool_option("Ant-v4", rest, "use_contact_forces", false);
  require_no_options("Ant-v4", rest);
  return std::make_unique<Ant>(contact_forces);
}

}  // namespace mdpo::env
