// The Python module's C++ half (_mdpo): the library's environments behind one generic binder,
// as EnvPool binds its C++ envs: every task through mdpo::env::Env, nothing per task. NumPy
// arrays in and out; Gymnasium's API itself is python/mdpo/envs.py. Bad input raises a Python
// exception with one sentence (pybind11 maps std::invalid_argument to ValueError).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mujoco_env/env.hpp"
#include "mujoco_env/render.hpp"

namespace py = pybind11;
using mdpo::env::Env;

namespace {

py::array_t<double> to_array(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

// One task, with the state Gymnasium's API needs beside it (closed or not, a renderer).
class PyEnv {
 public:
  explicit PyEnv(const std::string& id) : env_(mdpo::env::make_env(id)) {}

  const std::string& id() const { return env().id(); }
  int obs_dim() const { return env().obs_dim(); }
  int act_dim() const { return env().act_dim(); }
  py::array_t<double> low() const { return to_array(env().action_low()); }
  py::array_t<double> high() const { return to_array(env().action_high()); }
  int time_limit() const { return env().time_limit(); }
  double dt() const { return env().dt(); }

  py::array_t<double> reset(std::optional<std::uint64_t> seed) {
    return to_array(env().reset(seed));
  }

  // (obs, reward, terminated, truncated, reward terms): the action is a 1-D float64 array of
  // act_dim finite values, checked here so that a wrong one is a ValueError, never a crash.
  py::tuple step(const py::array_t<double, py::array::c_style>& action) {
    Env& e = env();
    if (action.ndim() != 1 || action.shape(0) != e.act_dim()) {
      throw std::invalid_argument(e.id() + ": the action must have shape (" +
                                  std::to_string(e.act_dim()) + ",), got " + shape_of(action));
    }
    mdpo::env::StepResult r;
    {
      py::gil_scoped_release free;  // MuJoCo's steps need no Python
      r = e.step(action.data());
    }
    py::dict terms;
    terms["reward_forward"] = r.terms.forward;
    terms["reward_healthy"] = r.terms.healthy;
    terms["reward_ctrl"] = -r.terms.ctrl_cost;
    terms["reward_contact"] = -r.terms.contact_cost;
    terms["reward_distance"] = -r.terms.distance_cost;
    terms["reward_velocity"] = -r.terms.velocity_cost;
    terms["unstable"] = r.unstable;
    return py::make_tuple(to_array(e.obs()), r.reward, r.terminated, r.truncated, terms);
  }

  py::array_t<std::uint8_t> render(int width, int height, const std::string& camera) {
    Env& e = env();
    if (!renderer_ || width != width_ || height != height_ || camera != camera_) {
      renderer_ = std::make_unique<mdpo::env::Renderer>(e, width, height, camera);
      width_ = width, height_ = height, camera_ = camera;
    }
    const mdpo::env::Frame& f = renderer_->render();
    py::array_t<std::uint8_t> out({f.height, f.width, 3});
    std::copy(f.rgb.begin(), f.rgb.end(), out.mutable_data());
    return out;
  }

  void close() {
    renderer_.reset();
    env_.reset();
  }
  bool closed() const { return !env_; }

 private:
  Env& env() const {
    if (!env_) throw std::runtime_error("this environment is closed");
    return *env_;
  }
  static std::string shape_of(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
  }

  std::unique_ptr<Env> env_;
  std::unique_ptr<mdpo::env::Renderer> renderer_;
  int width_ = 0, height_ = 0;
  std::string camera_;
};

}  // namespace

PYBIND11_MODULE(_mdpo, m) {
  m.doc() = "mdpo's C++ environments (use the mdpo package, not this module)";
  m.def("env_ids", &mdpo::env::env_ids, "the Gym ids of the tasks");
  py::class_<PyEnv>(m, "Env")
      .def(py::init<const std::string&>(), py::arg("id"))
      .def_property_readonly("id", &PyEnv::id)
      .def_property_readonly("obs_dim", &PyEnv::obs_dim)
      .def_property_readonly("act_dim", &PyEnv::act_dim)
      .def_property_readonly("low", &PyEnv::low)
      .def_property_readonly("high", &PyEnv::high)
      .def_property_readonly("time_limit", &PyEnv::time_limit)
      .def_property_readonly("dt", &PyEnv::dt)
      .def_property_readonly("closed", &PyEnv::closed)
      .def("reset", &PyEnv::reset, py::arg("seed") = py::none())
      .def("step", &PyEnv::step, py::arg("action"))
      .def("render", &PyEnv::render, py::arg("width") = 480, py::arg("height") = 480,
           py::arg("camera") = "")
      .def("close", &PyEnv::close);
}
