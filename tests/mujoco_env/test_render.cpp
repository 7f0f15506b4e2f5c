// Offscreen rendering (mujoco_env/render.hpp): a Walker2d frame shows the floor and the body,
// different states give different frames, the same state the same frame, rendering leaves the
// state alone, and bad cameras or sizes are one-line errors.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include <mujoco/mujoco.h>

#include "mujoco_env/mujoco_base.hpp"
#include "mujoco_env/render.hpp"

namespace mdpo::env {
namespace {

struct Counts {
  double variance = 0;
  int body = 0;  // pixels of the bodies' orange-brown (rgba 0.8 0.6 0.4, lit)
  int floor_dark = 0, floor_light = 0;  // in the bottom quarter: the checker's two kinds of square
};

Counts count(const Frame& f) {
  Counts c;
  double sum = 0, sum2 = 0;
  const int n = f.width * f.height;
  for (int i = 0; i < n; ++i) {
    const int r = f.rgb[3 * i], g = f.rgb[3 * i + 1], b = f.rgb[3 * i + 2];
    const double y = (r + g + b) / 3.0;
    sum += y;
    sum2 += y * y;
    if (r > g + 15 && g > b + 15) ++c.body;
    if (i / f.width >= f.height * 3 / 4 && b >= r) {
      c.floor_dark += y < 70;
      c.floor_light += y > 110;
    }
  }
  const double mean = sum / n;
  c.variance = sum2 / n - mean * mean;
  return c;
}

TEST_CASE("render: a Walker2d frame shows the floor and the body, not a blank image") {
  auto e = make_env("Walker2d-v4");
  e->reset(0);
  Renderer r(*e, 240, 240);
  CHECK(r.camera() == "track");
  const Frame& f = r.render();
  REQUIRE(f.rgb.size() == std::size_t{240} * 240 * 3);
  const Counts c = count(f);
  MESSAGE("body " << c.body << ", floor " << c.floor_dark << " dark " << c.floor_light
                  << " light, variance " << c.variance);
  CHECK(c.variance > 200);  // a blank frame has 0
  const int quarter = 240 * 240 / 4;
  CHECK(c.body > 240 * 240 / 100);  // the walker: a thin figure, ~2% of the frame
  CHECK(c.body < 240 * 240 / 4);
  CHECK(c.floor_dark > quarter / 10);  // both kinds of square of the checker floor
  CHECK(c.floor_light > quarter / 10);
}

TEST_CASE("render: a HalfCheetah 100 m out still runs on a drawn floor (the plane follows)") {
  auto e = make_env("HalfCheetah-v4");
  e->reset(0);
  auto* m = dynamic_cast<MujocoEnv*>(e.get());
  REQUIRE(m);
  m->data()->qpos[0] = 100;           // past the plane's drawn half-size, 40 m
  mj_forward(m->model(), m->data());  // the tracking camera follows the torso
  Renderer r(*e, 240, 240);
  const Counts c = count(r.render());
  MESSAGE("floor " << c.floor_dark << " dark " << c.floor_light << " light");
  const int quarter = 240 * 240 / 4;
  CHECK(c.floor_dark > quarter / 10);  // both kinds of square, as at the start
  CHECK(c.floor_light > quarter / 10);
}

TEST_CASE("render: the same state gives the same frame, another state another, the state stays") {
  auto e = make_env("Walker2d-v4");
  e->reset(0);
  Renderer r(*e, 96, 96);
  const Frame first = r.render();
  const EnvState before = e->capture();
  const Frame again = r.render();
  CHECK(first.rgb == again.rgb);
  const EnvState after = e->capture();
  CHECK(before.qpos == after.qpos);
  CHECK(before.qvel == after.qvel);
  CHECK(before.obs == after.obs);
  const std::vector<double> bend(static_cast<std::size_t>(e->act_dim()), 1.0);
  for (int i = 0; i < 10; ++i) e->step(bend.data());
  const Frame moved = r.render();
  int differ = 0;
  for (std::size_t i = 0; i < moved.rgb.size(); ++i) differ += moved.rgb[i] != first.rgb[i];
  CHECK(differ > 100);
}

TEST_CASE("render: every task has its default camera and renders a frame with something in it") {
  for (const std::string& id : env_ids()) {
    INFO(id);
    auto e = make_env(id);
    e->reset(1);
    Renderer r(*e, 64, 64);
    CHECK((r.camera() == "track" || r.camera() == "fixed"));
    CHECK(count(r.render()).variance > 50);
  }
}

TEST_CASE("render: an unknown camera or a bad size is a one-line error") {
  auto e = make_env("Hopper-v4");
  CHECK_THROWS_WITH_AS(Renderer(*e, 64, 64, "top"), "Hopper-v4 has no camera 'top' (it has: track)",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(Renderer(*e, 8, 64), "render: frame size 8x64 is outside 16..4096",
                       std::invalid_argument);
  CHECK(camera_names(*e) == std::vector<std::string>{"track"});
}

}  // namespace
}  // namespace mdpo::env
