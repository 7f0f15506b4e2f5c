// The Gym v4 semantics of HalfCheetah, Ant, Humanoid, Swimmer, InvertedDoublePendulum and
// Reacher: observation layouts, reward decompositions, termination, reset noise.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "make_env.hpp"
#include "mujoco_env/mujoco_base.hpp"

namespace mdpo::env {
namespace {

std::vector<double> action_of(const Env& e, std::uint64_t seed, double scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::vector<double> a(static_cast<std::size_t>(e.act_dim()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::uniform_real_distribution<double> u(e.action_low()[i], e.action_high()[i]);
    a[i] = scale * u(rng);
  }
  return a;
}

double sum_sq(const std::vector<double>& a) {
  double s = 0;
  for (double x : a) s += x * x;
  return s;
}

// Steps k times with actions of `seed` and returns the last result.
StepResult run(MujocoEnv& e, int k, std::uint64_t seed) {
  StepResult r;
  for (int t = 0; t < k; ++t) r = e.step(action_of(e, seed + t).data());
  return r;
}

TEST_CASE(
    "HalfCheetah and Swimmer: obs = positions then unclipped qvel, reward forward - control cost") {
  struct Case {
    const char* id;
    int first_pos;
    double ctrl_weight;
  };
  for (Case c : {Case{"HalfCheetah-v4", 1, 0.1}, Case{"Swimmer-v4", 2, 1e-4}}) {
    INFO(c.id);
    auto e = make(c.id);
    e->reset(2);
    run(*e, 5, 1);
    const double x_before = e->data()->qpos[0];
    const std::vector<double> a = action_of(*e, 99);
    StepResult r = e->step(a.data());
    const mjModel* m = e->model();
    const mjData* d = e->data();
    std::vector<double> want(d->qpos + c.first_pos, d->qpos + m->nq);
    want.insert(want.end(), d->qvel, d->qvel + m->nv);
    CHECK(e->obs() == want);
    CHECK(r.terms.forward == doctest::Approx((d->qpos[0] - x_before) / e->dt()).epsilon(1e-12));
    CHECK(r.terms.ctrl_cost == doctest::Approx(c.ctrl_weight * sum_sq(a)).epsilon(1e-12));
    CHECK(r.reward == doctest::Approx(r.terms.forward - r.terms.ctrl_cost).epsilon(1e-12));
    CHECK(r.terms.healthy == 0);
    // No termination, even far from the start: many steps of full-force actions.
    for (int t = 0; t < 300; ++t) CHECK_FALSE(e->step(action_of(*e, 7 + t).data()).terminated);
  }
  // HalfCheetah's velocities can exceed 10: they are not clipped.
  auto e = make("HalfCheetah-v4");
  e->reset(0);
  double largest = 0;
  for (int t = 0; t < 200; ++t) {
    e->step(action_of(*e, 500 + t).data());
    for (int i = 8; i < 17; ++i) largest = std::max(largest, std::abs(e->obs()[i]));
  }
  CHECK(largest > 10);
}

TEST_CASE("Ant: obs 27 or 111, forward from the torso's xpos, contact cost, 0.2 <= z <= 1") {
  for (bool contact : {false, true}) {
    INFO("contact forces " << contact);
    auto e = make(contact ? "Ant-v4:use_contact_forces=true" : "Ant-v4");
    e->reset(4);
    run(*e, 8, 3);
    const mjModel* m = e->model();
    const mjData* d = e->data();
    const double x_before = d->xpos[3 * 1];  // the torso, one mj_step behind qpos
    CHECK(x_before != d->qpos[0]);
    const std::vector<double> a = action_of(*e, 42);
    StepResult r = e->step(a.data());
    std::vector<double> want(d->qpos + 2, d->qpos + m->nq);
    want.insert(want.end(), d->qvel, d->qvel + m->nv);
    double contact_sq = 0;
    if (contact) {
      for (int i = 0; i < 6 * m->nbody; ++i) {
        want.push_back(std::clamp(d->cfrc_ext[i], -1.0, 1.0));
        contact_sq += want.back() * want.back();
      }
    }
    CHECK(e->obs() == want);
    CHECK(r.terms.forward == doctest::Approx((d->xpos[3] - x_before) / e->dt()).epsilon(1e-12));
    CHECK(r.terms.ctrl_cost == doctest::Approx(0.5 * sum_sq(a)).epsilon(1e-12));
    CHECK(r.terms.contact_cost == doctest::Approx(5e-4 * contact_sq).epsilon(1e-12));
    CHECK(r.terms.healthy == 1.0);
    CHECK(r.reward ==
          doctest::Approx(r.terms.forward + 1.0 - r.terms.ctrl_cost - r.terms.contact_cost)
              .epsilon(1e-12));
  }
  // The contacts are real: standing on the floor, some cfrc_ext entry is clipped to +-1.
  auto e = make("Ant-v4:use_contact_forces=true");
  e->reset(0);
  const std::vector<double> rest(8, 0.0);
  for (int t = 0; t < 20; ++t) e->step(rest.data());
  const std::vector<double>& o = e->obs();
  CHECK(std::count_if(o.begin() + 27, o.end(), [](double v) { return std::abs(v) == 1.0; }) > 0);
  // Health: 0.2 <= z <= 1.0, inclusive.
  for (auto [z, healthy] : {std::pair{0.2, true},
                            {1.0, true},
                            {std::nextafter(0.2, 0.0), false},
                            {std::nextafter(1.0, 2.0), false}}) {
    e->data()->qpos[2] = z;
    CHECK(e->evaluate(action_of(*e, 1).data(), 0.0).terminated == !healthy);
  }
  e->data()->qvel[3] = NAN;
  CHECK(e->evaluate(action_of(*e, 1).data(), 0.0).terminated);
}

TEST_CASE("Humanoid: the 376-dim obs, forward from the mass centre, control cost on +-0.4") {
  auto e = make("Humanoid-v4");
  e->reset(5);
  run(*e, 4, 11);
  const mjModel* m = e->model();
  const mjData* d = e->data();
  auto centre = [&] {
    double mass = 0, x = 0;
    for (int b = 0; b < m->nbody; ++b)
      mass += m->body_mass[b], x += m->body_mass[b] * d->xipos[3 * b];
    return x / mass;
  };
  const double c_before = centre();
  std::vector<double> a = action_of(*e, 77, 2.0);  // half of it beyond the bounds
  StepResult r = e->step(a.data());
  std::vector<double> want(d->qpos + 2, d->qpos + m->nq);
  want.insert(want.end(), d->qvel, d->qvel + m->nv);
  want.insert(want.end(), d->cinert, d->cinert + 10 * m->nbody);
  want.insert(want.end(), d->cvel, d->cvel + 6 * m->nbody);
  want.insert(want.end(), d->qfrc_actuator, d->qfrc_actuator + m->nv);
  want.insert(want.end(), d->cfrc_ext, d->cfrc_ext + 6 * m->nbody);
  REQUIRE(want.size() == 376);
  CHECK(e->obs() == want);
  double clipped = 0;
  for (double x : a) clipped += std::pow(std::clamp(x, -0.4, 0.4), 2);
  CHECK(r.terms.forward == doctest::Approx(1.25 * (centre() - c_before) / e->dt()).epsilon(1e-12));
  CHECK(r.terms.ctrl_cost == doctest::Approx(0.1 * clipped).epsilon(1e-12));
  CHECK(r.terms.healthy == 5.0);
  CHECK(r.reward == doctest::Approx(r.terms.forward + 5.0 - r.terms.ctrl_cost).epsilon(1e-12));
  for (auto [z, healthy] : {std::pair{1.5, true},
                            {1.0, false},
                            {2.0, false},
                            {std::nextafter(1.0, 2.0), true},
                            {std::nextafter(2.0, 1.0), true}}) {
    e->data()->qpos[2] = z;
    CHECK(e->evaluate(a.data(), 0.0).terminated == !healthy);
  }
}

TEST_CASE("InvertedDoublePendulum: obs layout, reward from the tip site, terminated at y <= 1") {
  auto e = make("InvertedDoublePendulum-v4");
  e->reset(3);
  run(*e, 3, 5);
  const std::vector<double> a = action_of(*e, 8);
  StepResult r = e->step(a.data());
  const mjData* d = e->data();
  std::vector<double> want = {d->qpos[0], std::sin(d->qpos[1]), std::sin(d->qpos[2]),
                              std::cos(d->qpos[1]), std::cos(d->qpos[2])};
  for (int i = 0; i < 3; ++i) want.push_back(std::clamp(d->qvel[i], -10.0, 10.0));
  for (int i = 0; i < 3; ++i) want.push_back(std::clamp(d->qfrc_constraint[i], -10.0, 10.0));
  CHECK(e->obs() == want);
  const double x = d->site_xpos[0], y = d->site_xpos[2];
  CHECK(y > 1.0);
  CHECK(r.terms.distance_cost == doctest::Approx(0.01 * x * x + (y - 2) * (y - 2)).epsilon(1e-12));
  CHECK(r.terms.velocity_cost ==
        doctest::Approx(1e-3 * d->qvel[1] * d->qvel[1] + 5e-3 * d->qvel[2] * d->qvel[2]));
  CHECK(r.reward == doctest::Approx(10 - r.terms.distance_cost - r.terms.velocity_cost));
  // With no control the poles fall: terminated once the tip is at or below 1, the 10 still paid.
  std::vector<double> zero(1, 0.0);
  StepResult last;
  int t = 0;
  for (; t < 1000 && !last.terminated; ++t) last = e->step(zero.data());
  CHECK(last.terminated);
  CHECK(d->site_xpos[2] <= 1.0);
  CHECK(last.terms.healthy == 10.0);
  d->site_xpos[2] = 1.0;
  CHECK(e->evaluate(zero.data(), 0).terminated);
  d->site_xpos[2] = std::nextafter(1.0, 2.0);
  CHECK_FALSE(e->evaluate(zero.data(), 0).terminated);
}

TEST_CASE("Reacher: obs layout, the distance read before the step, goal inside 0.2, limit 50") {
  auto e = make("Reacher-v4");
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    e->reset(seed);
    const mjData* d = e->data();
    CHECK(std::hypot(d->qpos[2], d->qpos[3]) < 0.2);
    for (int i = 0; i < 2; ++i) CHECK(std::abs(d->qpos[i]) <= 0.1);
    for (int i = 0; i < 2; ++i) CHECK(std::abs(d->qvel[i]) <= 0.005);
    CHECK(d->qvel[2] == 0);
    CHECK(d->qvel[3] == 0);
  }
  e->reset(1);
  run(*e, 3, 2);
  const mjModel* m = e->model();
  const mjData* d = e->data();
  const int tip = mj_name2id(m, mjOBJ_BODY, "fingertip"),
            target = mj_name2id(m, mjOBJ_BODY, "target");
  double dist_before = 0;
  for (int k = 0; k < 3; ++k)
    dist_before += std::pow(d->xpos[3 * tip + k] - d->xpos[3 * target + k], 2);
  dist_before = std::sqrt(dist_before);
  const std::vector<double> a = action_of(*e, 3);
  StepResult r = e->step(a.data());
  std::vector<double> want = {
      std::cos(d->qpos[0]), std::cos(d->qpos[1]), std::sin(d->qpos[0]), std::sin(d->qpos[1]),
      d->qpos[2],           d->qpos[3],           d->qvel[0],           d->qvel[1]};
  for (int k = 0; k < 3; ++k) want.push_back(d->xpos[3 * tip + k] - d->xpos[3 * target + k]);
  CHECK(e->obs() == want);
  CHECK(r.terms.distance_cost == dist_before);
  CHECK(r.reward == doctest::Approx(-dist_before - sum_sq(a)).epsilon(1e-12));
  int steps = 4;
  while (!r.truncated) r = e->step(a.data()), ++steps;
  CHECK(steps == 50);
  CHECK_FALSE(r.terminated);
}

TEST_CASE("reset noise: uniform on qpos, normal (scale 0.1) on qvel where Gym draws it so") {
  for (auto task : {std::tuple{"HalfCheetah-v4", 0.1, true},
                    {"Ant-v4", 0.1, true},
                    {"InvertedDoublePendulum-v4", 0.1, true},
                    {"Humanoid-v4", 0.01, false},
                    {"Swimmer-v4", 0.1, false}}) {
    // Named, not bound: doctest's macros capture them in lambdas (clang 14).
    const char* id = std::get<0>(task);
    const double qpos_noise = std::get<1>(task);
    const bool normal = std::get<2>(task);
    INFO(id);
    auto e = make(id);
    const mjModel* m = e->model();
    double beyond = 0;  // qvel entries beyond the uniform bound: only a normal draws them
    int n = 0;
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      e->reset(seed);
      for (int i = 0; i < m->nq; ++i)
        CHECK(std::abs(e->data()->qpos[i] - m->qpos0[i]) <= qpos_noise);
      for (int i = 0; i < m->nv; ++i, ++n) beyond += std::abs(e->data()->qvel[i]) > qpos_noise;
    }
    if (normal) {
      CHECK(beyond / n > 0.2);  // P(|N(0, 0.1^2)| > 0.1) = 0.32
    } else {
      CHECK(beyond == 0);
    }
    const std::vector<double> first = e->reset(3);
    CHECK(e->reset(3) == first);
  }
}

}  // namespace
}  // namespace mdpo::env
