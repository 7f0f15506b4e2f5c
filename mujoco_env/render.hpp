// Offscreen pictures of a task, with MuJoCo's own renderer (mjv_updateScene, mjr_render,
// mjr_overlay, mjr_readPixels) on an OpenGL context from EGL: Mesa's surfaceless platform and its
// software rasterizer (llvmpipe), so it needs no display and no GPU. EGL rather than OSMesa:
// Debian bookworm's Mesa ships EGL with llvmpipe (libegl-mesa0, libgl1-mesa-dri) and MuJoCo 2.2.2
// takes its GL functions from the current context, so nothing else is needed (OSMesa was not
// tried); measured ~26 frames/s at 480x480 for Walker2d on one core.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mujoco_env/env.hpp"

namespace mdpo::env {

class MujocoEnv;

// One RGB frame, rows top to bottom, 3 bytes per pixel.
struct Frame {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
};

class Renderer {
 public:
  // A renderer of env's task at width x height through the model's camera `camera` ("" is the
  // task's default: the tracking camera of the locomotion tasks, a fixed view of the others).
  // Throws std::runtime_error, one line saying what to install, if no GL context can be made;
  // std::invalid_argument for a camera the model does not have (naming those it has) or a size
  // outside [16, 4096].
  Renderer(const Env& env, int width, int height, const std::string& camera = "");
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The env's current state as a picture; `left` and `right` are drawn at the top left (two
  // columns, lines separated by '\n'). Reads the state only.
  const Frame& render(const std::string& left = "", const std::string& right = "");

  const std::string& camera() const { return camera_; }

 private:
  struct Gl;
  const MujocoEnv& env_;
  std::string camera_;
  std::unique_ptr<Gl> gl_;
  Frame frame_;
  std::vector<unsigned char> rows_;  // as OpenGL reads them: bottom to top
};

// The names of the model's cameras, in model order.
std::vector<std::string> camera_names(const Env& env);

}  // namespace mdpo::env
