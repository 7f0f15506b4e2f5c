// The tasks' Gym v4 semantics: sizes, observation layout, reward decomposition, termination at
// the health bounds, the terminal healthy reward, truncation, reset noise, capture and restore.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "make_env.hpp"
#include "mujoco_env/mujoco_base.hpp"

namespace mdpo::env {
namespace {

std::vector<double> random_action(const Env& e, std::mt19937_64& rng) {
  std::vector<double> a(static_cast<std::size_t>(e.act_dim()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::uniform_real_distribution<double> u(e.action_low()[i], e.action_high()[i]);
    a[i] = u(rng);
  }
  return a;
}

TEST_CASE("tasks: sizes, bounds, dt and time limits as in Gym v4") {
  struct Want {
    const char* id;
    int obs, act;
    double bound, dt;
    int time_limit = 1000;
  };
  for (Want w : {Want{"Walker2d-v4", 17, 6, 1, 0.008}, Want{"Hopper-v4", 11, 3, 1, 0.008},
                 Want{"HalfCheetah-v4", 17, 6, 1, 0.05}, Want{"Ant-v4", 27, 8, 1, 0.05},
                 Want{"Ant-v4:use_contact_forces=true", 111, 8, 1, 0.05},
                 Want{"Humanoid-v4", 376, 17, 0.4, 0.015}, Want{"Swimmer-v4", 8, 2, 1, 0.04},
                 Want{"InvertedPendulum-v4", 4, 1, 3, 0.04},
                 Want{"InvertedDoublePendulum-v4", 11, 1, 1, 0.05},
                 Want{"Reacher-v4", 11, 2, 1, 0.02, 50}}) {
    INFO(w.id);
    auto e = make_env(w.id);
    CHECK(std::string(w.id).rfind(e->id(), 0) == 0);
    CHECK(e->obs_dim() == w.obs);
    CHECK(e->act_dim() == w.act);
    CHECK(e->dt() == doctest::Approx(w.dt).epsilon(1e-12));
    CHECK(e->time_limit() == w.time_limit);
    for (int i = 0; i < e->act_dim(); ++i) {
      CHECK(e->action_low()[i] == -w.bound);
      CHECK(e->action_high()[i] == w.bound);
    }
    CHECK(e->reset(1).size() == static_cast<std::size_t>(w.obs));
  }
  CHECK_THROWS_WITH_AS(make_env("Walker2d-v3"),
                       "unknown environment 'Walker2d-v3' (known: Walker2d-v4, Hopper-v4, "
                       "HalfCheetah-v4, Ant-v4, Humanoid-v4, Swimmer-v4, InvertedPendulum-v4, "
                       "InvertedDoublePendulum-v4, Reacher-v4)",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(make_env("Hopper-v4:x=1"), "Hopper-v4: unknown option 'x'",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(make_env("Ant-v4:use_contact_forces=yes"),
                       "Ant-v4: option use_contact_forces must be true or false, got 'yes'",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(make_env("Ant-v4:use_contact_forces"),
                       "Ant-v4: option 'use_contact_forces' is not key=value",
                       std::invalid_argument);
}

TEST_CASE("Walker2d and Hopper: obs = qpos[1:] then qvel clipped to +-10") {
  for (const char* id : {"Walker2d-v4", "Hopper-v4"}) {
    auto e = make(id);
    e->reset(3);
    mjData* d = e->data();
    const int nq = e->model()->nq, nv = e->model()->nv;
    for (int i = 0; i < nv; ++i) d->qvel[i] = (i % 2 ? 25.0 : -0.5 * i);
    std::vector<double> a(static_cast<std::size_t>(e->act_dim()), 0.1);
    e->step(a.data());
    const std::vector<double>& o = e->obs();
    REQUIRE(o.size() == static_cast<std::size_t>(nq - 1 + nv));
    for (int i = 1; i < nq; ++i) CHECK(o[i - 1] == d->qpos[i]);
    for (int i = 0; i < nv; ++i) CHECK(o[nq - 1 + i] == std::clamp(d->qvel[i], -10.0, 10.0));
  }
}

TEST_CASE("InvertedPendulum: obs = qpos then qvel, reward 1, terminated past |angle| 0.2") {
  auto e = make("InvertedPendulum-v4");
  e->reset(4);
  double a = 0.0;
  StepResult r = e->step(&a);
  const mjData* d = e->data();
  CHECK(e->obs() == std::vector<double>{d->qpos[0], d->qpos[1], d->qvel[0], d->qvel[1]});
  CHECK(r.reward == 1.0);
  e->data()->qpos[1] = 0.2;
  CHECK_FALSE(e->evaluate(&a, 0).terminated);
  e->data()->qpos[1] = std::nextafter(0.2, 1.0);
  CHECK(e->evaluate(&a, 0).terminated);
  e->data()->qpos[1] = -std::nextafter(0.2, 1.0);
  CHECK(e->evaluate(&a, 0).terminated);
}

TEST_CASE("Walker2d and Hopper: reward = forward + healthy - control cost, as Gym computes it") {
  std::mt19937_64 rng(5);
  for (const char* id : {"Walker2d-v4", "Hopper-v4"}) {
    auto e = make(id);
    e->reset(5);
    for (int t = 0; t < 20; ++t) {
      std::vector<double> a = random_action(*e, rng);
      const double x0 = e->data()->qpos[0];
      StepResult r = e->step(a.data());
      const double x1 = e->data()->qpos[0];
      double sq = 0;
      for (double v : a) sq += v * v;
      CHECK(r.terms.forward == doctest::Approx((x1 - x0) / e->dt()).epsilon(1e-12));
      CHECK(r.terms.healthy == 1.0);
      CHECK(r.terms.ctrl_cost == doctest::Approx(1e-3 * sq).epsilon(1e-12));
      CHECK(r.reward == doctest::Approx(r.terms.forward + 1.0 - 1e-3 * sq).epsilon(1e-12));
      if (r.terminated) break;
    }
  }
}

// Places qpos[index] at `value` and asks the task whether that state is terminal.
bool terminal_at(MujocoEnv& e, int index, double value) {
  e.reset(1);
  e.data()->qpos[index] = value;
  std::vector<double> a(static_cast<std::size_t>(e.act_dim()), 0.0);
  return e.evaluate(a.data(), e.data()->qpos[0]).terminated;
}

TEST_CASE("Walker2d: healthy iff 0.8 < z < 2 and -1 < angle < 1, strictly") {
  auto e = make("Walker2d-v4");
  const double in = 1e-9;
  CHECK_FALSE(terminal_at(*e, 1, 0.8 + in));
  CHECK(terminal_at(*e, 1, 0.8));
  CHECK_FALSE(terminal_at(*e, 1, 2.0 - in));
  CHECK(terminal_at(*e, 1, 2.0));
  CHECK_FALSE(terminal_at(*e, 2, 1.0 - in));
  CHECK(terminal_at(*e, 2, 1.0));
  CHECK_FALSE(terminal_at(*e, 2, -1.0 + in));
  CHECK(terminal_at(*e, 2, -1.0));
}

TEST_CASE("Hopper: healthy iff z > 0.7, -0.2 < angle < 0.2 and |state[2:]| < 100, strictly") {
  auto e = make("Hopper-v4");
  const double in = 1e-9;
  CHECK_FALSE(terminal_at(*e, 1, 0.7 + in));
  CHECK(terminal_at(*e, 1, 0.7));
  CHECK_FALSE(terminal_at(*e, 2, 0.2 - in));
  CHECK(terminal_at(*e, 2, 0.2));
  CHECK(terminal_at(*e, 2, -0.2));
  CHECK_FALSE(terminal_at(*e, 3, -100 + in));  // a joint angle: only the +-100 bound applies
  CHECK(terminal_at(*e, 3, -100));
  CHECK(terminal_at(*e, 3, NAN));
  CHECK_FALSE(terminal_at(*e, 1, 50.0));  // z has no upper bound
  e->reset(1);
  e->data()->qvel[0] = 150;  // x velocity is state[6]: bounded too
  std::vector<double> a(3, 0.0);
  CHECK(e->evaluate(a.data(), 0).terminated);
}

TEST_CASE("the healthy reward is paid on the terminating step (v4)") {
  for (const char* id : {"Walker2d-v4", "Hopper-v4"}) {
    auto e = make(id);
    e->reset(2);
    e->data()->qpos[1] = 0.3;  // far below the healthy height
    std::vector<double> a(static_cast<std::size_t>(e->act_dim()), 0.0);
    StepResult r = e->step(a.data());
    CHECK(r.terminated);
    CHECK_FALSE(r.truncated);
    CHECK(r.terms.healthy == 1.0);
  }
}

TEST_CASE("truncation, not termination, at step 1000") {
  // A PD controller keeps the pendulum up for the whole episode.
  auto e = make("InvertedPendulum-v4");
  e->reset(8);
  int steps = 0;
  StepResult r;
  do {
    double a = std::clamp(10.0 * e->obs()[1] + 3.0 * e->obs()[3] + 1.0 * e->obs()[2], -3.0, 3.0);
    r = e->step(&a);
    ++steps;
    REQUIRE_FALSE(r.terminated);
  } while (!r.truncated);
  CHECK(steps == 1000);
  // And for a walker restored at step 999 of its episode.
  auto w = make("Walker2d-v4");
  w->reset(1);
  EnvState s = w->capture();
  s.steps = 999;
  w->restore(s);
  std::vector<double> a(6, 0.0);
  r = w->step(a.data());
  CHECK(r.truncated);
  CHECK_FALSE(r.terminated);
}

TEST_CASE("reset noise: within its bounds, reproducible per seed, continuing without one") {
  for (auto task : {std::pair<const char*, double>{"Walker2d-v4", 5e-3},
                    {"Hopper-v4", 5e-3},
                    {"InvertedPendulum-v4", 1e-2}}) {
    const char* id = task.first;  // named, not bound: doctest's macros capture it (clang 14)
    const double noise = task.second;
    INFO(std::string(id));
    auto e = make(id);
    const mjModel* m = e->model();
    std::vector<double> first;
    for (std::uint64_t seed : {0, 1, 2}) {
      e->reset(seed);
      for (int i = 0; i < m->nq; ++i) CHECK(std::abs(e->data()->qpos[i] - m->qpos0[i]) <= noise);
      for (int i = 0; i < m->nv; ++i) CHECK(std::abs(e->data()->qvel[i]) <= noise);
      if (seed == 0) first = e->obs();
      if (seed > 0) CHECK(e->obs() != first);
    }
    const std::vector<double> again = e->reset(0);
    CHECK(again == first);
    CHECK(e->reset() != first);  // the stream goes on
    auto other = make(id);
    other->reset(0);
    CHECK(other->reset() == e->obs());  // the same sequence in a second env
  }
}

TEST_CASE("capture -> restore -> step reproduces the same trajectory bit for bit") {
  std::mt19937_64 rng(9);
  std::vector<std::string> ids = env_ids();
  ids.push_back("Ant-v4:use_contact_forces=true");
  for (const std::string& id : ids) {
    INFO(id);
    auto e = make(id);
    e->reset(6);
    for (int t = 0; t < 10; ++t) e->step(random_action(*e, rng).data());
    const EnvState s = e->capture();
    std::vector<std::vector<double>> actions;
    std::vector<std::vector<double>> obs;
    std::vector<double> rewards;
    for (int t = 0; t < 30; ++t) {
      actions.push_back(random_action(*e, rng));
      StepResult r = e->step(actions.back().data());
      obs.push_back(e->obs());
      rewards.push_back(r.reward);
      if (r.terminated) break;
    }
    const std::vector<double> next_reset = e->reset();
    e->restore(s);
    CHECK(e->obs() == s.obs);
    for (std::size_t t = 0; t < actions.size(); ++t) {
      StepResult r = e->step(actions[t].data());
      CHECK(e->obs() == obs[t]);
      CHECK(r.reward == rewards[t]);
    }
    CHECK(e->reset() == next_reset);  // the reset-noise stream was restored too
  }
}

TEST_CASE("restore leaves qpos as captured: a free joint's quaternion is not renormalized") {
  // mj_forward normalizes quaternions in qpos in place, and normalizing twice can change the
  // last bit; the step after a restore must start from the captured qpos, as the original did.
  auto e = make("Ant-v4");
  e->reset(2);
  const double q[4] = {0.9, 0.1, 0.2, 0.3};  // norm 0.975: MuJoCo normalizes it when stepping
  std::copy(q, q + 4, e->data()->qpos + 3);
  const EnvState s = e->capture();
  std::vector<double> a(8, 0.3), after;
  e->step(a.data());
  after = e->obs();
  e->restore(s);
  CHECK(std::equal(s.qpos.begin(), s.qpos.end(), e->data()->qpos));
  e->step(a.data());
  CHECK(e->obs() == after);
}

TEST_CASE("bad input: a non-finite action, a missing or broken model, a MuJoCo error") {
  auto e = make("Hopper-v4");
  e->reset(1);
  double a[3] = {0, NAN, 0};
  CHECK_THROWS_WITH_AS(e->step(a), "Hopper-v4: action[1] is nan (actions must be finite)",
                       std::invalid_argument);
  a[1] = INFINITY;
  CHECK_THROWS_AS(e->step(a), std::invalid_argument);
  CHECK_THROWS_WITH_AS(load_model_file("/nonexistent/walker.xml"),
                       doctest::Contains("/nonexistent/walker.xml: cannot load model"),
                       std::runtime_error);
  const std::string broken = "/tmp/mdpo_broken_model.xml";
  std::ofstream(broken) << "<mujoco><worldbody><body><geom type='sphere'/></body>";
  CHECK_THROWS_WITH_AS(load_model_file(broken),
                       doctest::Contains("mdpo_broken_model.xml: cannot load model"),
                       std::runtime_error);
  install_mujoco_error_handler();
  CHECK_THROWS_WITH_AS(mju_error("boom"), "MuJoCo error: boom", std::runtime_error);
  EnvState s = e->capture();
  s.qpos.pop_back();
  CHECK_THROWS_WITH_AS(e->restore(s), "Hopper-v4: the saved state does not fit this model",
                       std::invalid_argument);
}

TEST_CASE("an unstable step is flagged, not silently reset") {
  auto e = make("Hopper-v4");
  e->reset(1);
  std::vector<double> a(3, 0.0);
  CHECK_FALSE(e->step(a.data()).unstable);
  e->data()->qvel[3] = 1e12;  // beyond mjMAXVAL: MuJoCo resets the data and warns
  CHECK(e->step(a.data()).unstable);
}

}  // namespace
}  // namespace mdpo::env
