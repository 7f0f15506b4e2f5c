#include "mujoco_env/render.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "mujoco_env/mujoco_base.hpp"

#ifdef MDPO_HAVE_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>
#endif

namespace mdpo::env {

namespace {

const MujocoEnv& mujoco_env_of(const Env& env) {
  const auto* m = dynamic_cast<const MujocoEnv*>(&env);
  if (!m) throw std::invalid_argument(env.id() + ": not a MuJoCo task, nothing to render");
  return *m;
}

// A plane's size only sets how far MuJoCo draws it (its collision is infinite): a body that runs
// past the edge (HalfCheetah passes Gym's 40 m within an episode) would move through empty space.
// So each horizontal plane of the model is drawn centred under the camera, shifted by whole
// periods of its texture so that the pattern stays where it is in the world. Drawing only: the
// model and its dynamics are untouched.
void follow_floor(mjvScene& scene) {
  const float* eye = scene.camera[0].pos;
  for (int i = 0; i < scene.ngeom; ++i) {
    mjvGeom& g = scene.geoms[i];
    if (g.type != mjGEOM_PLANE || g.objtype != mjOBJ_GEOM || g.mat[8] < 0.999f) continue;
    for (int axis = 0; axis < 2; ++axis) {
      const float period = g.texrepeat[axis] > 0 ? 2 * g.size[axis] / g.texrepeat[axis] : 0;
      float shift = eye[axis] - g.pos[axis];
      if (period > 0) shift = period * std::round(shift / period);
      g.pos[axis] += shift;
    }
  }
}

}  // namespace

std::vector<std::string> camera_names(const Env& env) {
  const mjModel* m = mujoco_env_of(env).model();
  std::vector<std::string> names;
  for (int i = 0; i < m->ncam; ++i) names.emplace_back(mj_id2name(m, mjOBJ_CAMERA, i));
  return names;
}

#ifdef MDPO_HAVE_EGL

// The GL context and MuJoCo's visual state: a model copy (its offscreen size set to the frame's),
// the scene, the camera and the mjr context.
struct Renderer::Gl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  mjModel* model = nullptr;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext mjr;
  bool scene_made = false, mjr_made = false;

  ~Gl() {
    if (mjr_made) mjr_freeContext(&mjr);
    if (scene_made) mjv_freeScene(&scene);
    if (model) mj_deleteModel(model);
    if (context != EGL_NO_CONTEXT) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, context);
    }
  }

  void make_current() const {
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      throw std::runtime_error("render: eglMakeCurrent failed (EGL error " +
                               std::to_string(eglGetError()) + ")");
    }
  }
};

namespace {

constexpr const char* kInstall =
    "; install Mesa's EGL and software renderer (scripts/install-deps: libegl1, libegl-mesa0, "
    "libgl1-mesa-dri)";

// Mesa's surfaceless platform: an EGL display with no window system behind it.
EGLDisplay surfaceless_display() {
  static const EGLDisplay display = [] {
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    EGLDisplay d = get_display
                       ? get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr)
                       : EGL_NO_DISPLAY;
    EGLint major = 0, minor = 0;
    if (d != EGL_NO_DISPLAY && !eglInitialize(d, &major, &minor)) d = EGL_NO_DISPLAY;
    return d;
  }();
  if (display == EGL_NO_DISPLAY) {
    throw std::runtime_error(std::string("render: no EGL display (Mesa's surfaceless platform)") +
                             kInstall);
  }
  return display;
}

}  // namespace

Renderer::Renderer(const Env& env, int width, int height, const std::string& camera)
    : env_(mujoco_env_of(env)),
      camera_(camera.empty() ? env_.default_camera() : camera),
      gl_(std::make_unique<Gl>()) {
  if (width < 16 || width > 4096 || height < 16 || height > 4096) {
    throw std::invalid_argument("render: frame size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is outside 16..4096");
  }
  const mjModel* m = env_.model();
  const int cam = mj_name2id(m, mjOBJ_CAMERA, camera_.c_str());
  if (cam < 0) {
    std::string names;
    for (const std::string& n : camera_names(env)) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument(env.id() + " has no camera '" + camera_ + "' (it has: " + names +
                                ")");
  }
  Gl& g = *gl_;
  g.display = surfaceless_display();
  const EGLint attributes[] = {EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(g.display, attributes, &config, 1, &n) || n == 0 ||
      !eglBindAPI(EGL_OPENGL_API)) {
    throw std::runtime_error(std::string("render: no EGL config for desktop OpenGL") + kInstall);
  }
  g.context = eglCreateContext(g.display, config, EGL_NO_CONTEXT, nullptr);
  if (g.context == EGL_NO_CONTEXT) {
    throw std::runtime_error(std::string("render: no OpenGL context") + kInstall);
  }
  g.make_current();
  g.model = mj_copyModel(nullptr, m);
  g.model->vis.global.offwidth = width;
  g.model->vis.global.offheight = height;
  mjv_defaultScene(&g.scene);
  mjv_defaultCamera(&g.camera);
  mjv_defaultOption(&g.option);
  mjr_defaultContext(&g.mjr);
  mjv_makeScene(g.model, &g.scene, 2000);
  g.scene_made = true;
  mjr_makeContext(g.model, &g.mjr, mjFONTSCALE_150);
  g.mjr_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &g.mjr);
  if (g.mjr.offWidth < width || g.mjr.offHeight < height) {
    throw std::runtime_error("render: the offscreen buffer is smaller than the frame");
  }
  g.camera.type = mjCAMERA_FIXED;
  g.camera.fixedcamid = cam;
  frame_.width = width;
  frame_.height = height;
  frame_.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  rows_.resize(frame_.rgb.size());
}

Renderer::~Renderer() = default;

const Frame& Renderer::render(const std::string& left, const std::string& right) {
  Gl& g = *gl_;
  g.make_current();
  const mjrRect viewport = {0, 0, frame_.width, frame_.height};
  mjv_updateScene(g.model, env_.data(), &g.option, nullptr, &g.camera, mjCAT_ALL, &g.scene);
  follow_floor(g.scene);
  mjr_render(viewport, &g.scene, &g.mjr);
  if (!left.empty() || !right.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, left.c_str(), right.c_str(), &g.mjr);
  }
  mjr_readPixels(rows_.data(), nullptr, viewport, &g.mjr);
  const std::size_t row = static_cast<std::size_t>(frame_.width) * 3;
  for (int y = 0; y < frame_.height; ++y) {  // OpenGL's first row is the bottom one
    std::memcpy(frame_.rgb.data() + y * row, rows_.data() + (frame_.height - 1 - y) * row, row);
  }
  return frame_;
}

#else

struct Renderer::Gl {};

Renderer::Renderer(const Env& env, int, int, const std::string&) : env_(mujoco_env_of(env)) {
  throw std::runtime_error(
      "render: this build has no EGL (install libegl-dev with scripts/install-deps, then "
      "rebuild)");
}
Renderer::~Renderer() = default;
const Frame& Renderer::render(const std::string&, const std::string&) { return frame_; }

#endif

}  // namespace mdpo::env
