// The Python module's C++ half (_mdpo): the library's environments behind one generic binder,
// as EnvPool binds its C++ envs: every task through mdpo::env::Env, nothing per task. NumPy
// arrays in and out; Gymnasium's API itself is python/mdpo/envs.py. Bad input raises a Python
// exception with one sentence (pybind11 maps std::invalid_argument to ValueError).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mujoco_env/env.hpp"
#include "mujoco_env/render.hpp"
#include "nn/archive.hpp"
#include "python/object_env.hpp"
#include "rl/config.hpp"
#include "rl/evaluate.hpp"
#include "rl/trainer.hpp"
#include "rl/video.hpp"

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

// n copies of a task stepped in C++, one call for all, the GIL released: Gymnasium's VectorEnv
// with its default autoreset (1.0, "next step"): a copy whose episode ended is reset by the
// next step(), which returns its first observation, reward 0 and neither flag.
class PyVecEnv {
 public:
  PyVecEnv(const std::string& id, int n) {
    if (n < 1) throw std::invalid_argument("make_vec: the number of copies must be at least 1");
    for (int i = 0; i < n; ++i) envs_.push_back(mdpo::env::make_env(id));
    done_.assign(static_cast<std::size_t>(n), false);
  }
  int num_envs() const { return static_cast<int>(envs_.size()); }
  const Env& first() const { return *envs_.at(0); }

  // Copy i is seeded with seed + i (Gymnasium's seeding of a vector env).
  py::array_t<double> reset(std::optional<std::uint64_t> seed) {
    const int n = num_envs(), d = first().obs_dim();
    py::array_t<double> obs({n, d});
    for (int i = 0; i < n; ++i) {
      const auto& o =
          envs_[i]->reset(seed ? std::optional<std::uint64_t>(*seed + i) : std::nullopt);
      std::copy(o.begin(), o.end(), obs.mutable_data(i, 0));
      done_[static_cast<std::size_t>(i)] = false;
    }
    return obs;
  }

  py::tuple step(const py::array_t<double, py::array::c_style>& actions) {
    const int n = num_envs(), d = first().obs_dim(), a = first().act_dim();
    if (actions.ndim() != 2 || actions.shape(0) != n || actions.shape(1) != a) {
      throw std::invalid_argument(first().id() + ": the actions must have shape (" +
                                  std::to_string(n) + ", " + std::to_string(a) + ")");
    }
    py::array_t<double> obs({n, d}), reward(n);
    py::array_t<bool> terminated(n), truncated(n);
    const double* act = actions.data();
    double* o = obs.mutable_data();
    double* r = reward.mutable_data();
    bool* te = terminated.mutable_data();
    bool* tr = truncated.mutable_data();
    {
      py::gil_scoped_release free;
      for (int i = 0; i < n; ++i) {
        Env& e = *envs_[static_cast<std::size_t>(i)];
        const std::vector<double>* next;
        if (done_[static_cast<std::size_t>(i)]) {  // autoreset: this step starts a new episode
          next = &e.reset();
          r[i] = 0, te[i] = tr[i] = false;
        } else {
          const mdpo::env::StepResult s = e.step(act + static_cast<std::size_t>(i) * a);
          next = &e.obs();
          r[i] = s.reward, te[i] = s.terminated, tr[i] = s.truncated;
        }
        done_[static_cast<std::size_t>(i)] = te[i] || tr[i];
        std::copy(next->begin(), next->end(), o + static_cast<std::size_t>(i) * d);
      }
    }
    return py::make_tuple(obs, reward, terminated, truncated, py::dict());
  }

 private:
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<bool> done_;
};

// `mdpo train` with these arguments (the CLI's flag names and table), in this process, the GIL
// released: the same run folder as the command writes. Its progress lines go to stderr. With
// `env` (and `eval_env`), Python objects with Gymnasium's API are the run's two environments;
// `callback(progress: dict)` is called after each progress row and evaluation, and False stops
// the run with a checkpoint.
py::dict train(const std::vector<std::string>& args, py::object env, py::object eval_env,
               py::object callback) {
  const mdpo::rl::TrainConfig c = mdpo::rl::train_config(args);
  mdpo::rl::TrainHooks hooks;
  if (!env.is_none()) {
    if (eval_env.is_none()) throw std::invalid_argument("train: env needs an eval_env beside it");
    // The first env made is the training env, the second the evaluation env. The objects are
    // borrowed under the GIL here, before the trainer runs without it.
    hooks.make_env = [objects = std::vector<py::handle>{env, eval_env}, made = std::size_t(0),
                      id = c.env]() mutable -> std::unique_ptr<Env> {
      py::gil_scoped_acquire gil;
      return std::make_unique<mdpo::python::ObjectEnv>(
          py::reinterpret_borrow<py::object>(objects.at(made++)), id);
    };
  }
  if (!callback.is_none()) {
    hooks.on_progress = [&callback](const mdpo::rl::TrainProgress& p) {
      py::gil_scoped_acquire gil;
      py::dict d;
      d["step"] = p.step;
      d["episodes"] = p.episodes;
      d["updates"] = p.updates;
      d["evaluated"] = p.evaluated;
      d["last_eval"] = p.last_eval;
      const py::object r = callback(d);
      return r.is_none() || r.cast<bool>();
    };
  }
  mdpo::rl::TrainResult r;
  {
    py::gil_scoped_release free;
    r = mdpo::rl::train(c, std::cerr, hooks);
  }
  py::dict out;
  out["run_dir"] = r.run_dir;
  out["last_eval"] = r.last_eval;
  out["interrupted"] = r.interrupted;
  out["paused"] = r.paused;
  out["stopped"] = r.stopped;
  out["step"] = r.step;
  out["signal"] = r.signal;
  return out;
}

// A saved policy's deterministic (tanh(mu)) or sampled actions, in its task's bounds: a built-in
// task's, or, for a policy trained on a Python env, the `low` and `high` given.
class PyPolicy {
 public:
  PyPolicy(const std::string& path, std::optional<std::vector<double>> low,
           std::optional<std::vector<double>> high)
      : saved_(mdpo::rl::load_saved_policy(path, !low && !high)) {
    const auto a = static_cast<std::size_t>(saved_.policy.config().act_dim);
    if (low || high) {
      if (!low || !high || low->size() != a || high->size() != a) {
        throw std::invalid_argument("the action bounds must be two arrays of " + std::to_string(a) +
                                    " values");
      }
      low_ = *low, high_ = *high;
      return;
    }
    env_ = mdpo::env::make_env(saved_.env_id);
    low_ = env_->action_low(), high_ = env_->action_high();
  }
  const std::string& env_id() const { return saved_.env_id; }
  // How the heads' outputs are bounded, for a model that reimplements the policy (PyTorch).
  py::dict bounds() const {
    const mdpo::rl::PolicyConfig& c = saved_.policy.config();
    py::dict d;
    const bool tanh = c.log_std_bound == mdpo::rl::LogStdBound::kTanh;
    d["log_std"] = tanh ? "tanh" : "clamp";
    d["log_std_min"] = tanh ? mdpo::rl::kTanhLogStdMin : c.log_std_min;
    d["log_std_max"] = c.log_std_max;
    d["mean_bound"] = c.mean_bound;  // 0: none
    return d;
  }

  // `mdpo eval`: deterministic episodes from `seed`; with files (.mp4, .gif), recorded there.
  std::vector<double> evaluate(int episodes, std::uint64_t seed,
                               const std::vector<std::string>& files, int width, int height) {
    if (episodes < 1) throw std::invalid_argument("evaluate: episodes must be at least 1");
    if (!env_) {
      throw std::invalid_argument("evaluate: " + saved_.env_id +
                                  " is not a built-in task; step your env with predict()");
    }
    mdpo::rl::VideoOptions video;
    video.files = files;
    video.width = width;
    video.height = height;
    py::gil_scoped_release free;
    return files.empty()
               ? mdpo::rl::evaluate_policy(saved_.policy, *env_, episodes, seed)
               : mdpo::rl::evaluate_with_video(saved_.policy, *env_, episodes, seed, video);
  }

  // Every parameter by its archive name (actor.trunk.0.weight, ...), as saved: weights in x out.
  py::dict parameters() const {
    py::dict out;
    for (const auto* p :
         static_cast<const mdpo::rl::TanhGaussianPolicy<float>&>(saved_.policy).parameters()) {
      py::array_t<float> a({p->value.rows(), p->value.cols()});
      for (mdpo::ad::Index i = 0; i < p->value.rows(); ++i)
        for (mdpo::ad::Index j = 0; j < p->value.cols(); ++j) a.mutable_at(i, j) = p->value(i, j);
      out[py::str(p->name)] = a;
    }
    return out;
  }

  // obs: (n, obs_dim) float64; noise: (n, act_dim) standard normal, for sampled actions.
  py::array_t<double> act(const py::array_t<double, py::array::c_style>& obs, bool deterministic,
                          std::optional<py::array_t<double, py::array::c_style>> noise) {
    const int d = static_cast<int>(saved_.policy.config().obs_dim);
    const int a = static_cast<int>(low_.size());
    if (obs.ndim() != 2 || obs.shape(1) != d) {
      throw std::invalid_argument(saved_.env_id + ": observations must have shape (n, " +
                                  std::to_string(d) + ")");
    }
    const py::ssize_t n = obs.shape(0);
    mdpo::ad::Matrix<float> o(1, d), eps = mdpo::ad::Matrix<float>::Zero(1, a), action(1, a);
    if (!deterministic &&
        (!noise || noise->ndim() != 2 || noise->shape(0) != n || noise->shape(1) != a)) {
      throw std::invalid_argument("sampled actions need noise of shape (n, " + std::to_string(a) +
                                  ")");
    }
    py::array_t<double> out({n, static_cast<py::ssize_t>(a)});
    for (py::ssize_t i = 0; i < n; ++i) {
      for (int j = 0; j < d; ++j) o(0, j) = static_cast<float>(obs.at(i, j));
      if (!deterministic)
        for (int j = 0; j < a; ++j) eps(0, j) = static_cast<float>(noise->at(i, j));
      mdpo::rl::policy_action(saved_.policy, tape_, o, eps, deterministic, action);
      for (int j = 0; j < a; ++j) {
        out.mutable_at(i, j) = mdpo::rl::to_bounds(action(0, j), low_[j], high_[j]);
      }
    }
    return out;
  }

 private:
  mdpo::rl::SavedPolicy saved_;
  std::unique_ptr<Env> env_;  // a built-in task's, for evaluate(); none for a Python env's policy
  std::vector<double> low_, high_;
  mdpo::ad::Tape<float> tape_;
};

}  // namespace

PYBIND11_MODULE(_mdpo, m) {
  m.doc() = "mdpo's C++ environments (use the mdpo package, not this module)";
  m.def("env_ids", &mdpo::env::env_ids, "the Gym ids of the tasks");
  // Bad flags, settings and files are the caller's: ValueError, with mdpo's one line.
  py::register_exception<mdpo::rl::UsageError>(m, "UsageError", PyExc_ValueError);
  py::register_exception<mdpo::nn::FormatError>(m, "FormatError", PyExc_ValueError);
  py::register_exception<mdpo::rl::Diverged>(m, "Diverged", PyExc_FloatingPointError);
  m.def("train", &train, py::arg("args"), py::arg("env") = py::none(),
        py::arg("eval_env") = py::none(), py::arg("callback") = py::none(),
        "mdpo train ARGS in this process");
  m.def("train_help", &mdpo::rl::train_help);
  m.def("save_policy", &mdpo::rl::save_policy_file, py::arg("source"), py::arg("path"),
        "the policy of a run folder or file, alone, as a policy file (atomic)");
  m.def("check_train_args", [](const std::vector<std::string>& args) {
    mdpo::rl::TrainConfig c = mdpo::rl::parse_train_args(args);
    mdpo::rl::finalize(c);
  });
  py::class_<PyPolicy>(m, "Policy")
      .def(py::init<const std::string&, std::optional<std::vector<double>>,
                    std::optional<std::vector<double>>>(),
           py::arg("path"), py::arg("low") = py::none(), py::arg("high") = py::none())
      .def_property_readonly("env_id", &PyPolicy::env_id)
      .def_property_readonly("bounds", &PyPolicy::bounds)
      .def("parameters", &PyPolicy::parameters)
      .def("evaluate", &PyPolicy::evaluate, py::arg("episodes") = 10, py::arg("seed") = 12345,
           py::arg("files") = std::vector<std::string>{}, py::arg("width") = 480,
           py::arg("height") = 480)
      .def("act", &PyPolicy::act, py::arg("obs"), py::arg("deterministic") = true,
           py::arg("noise") = py::none());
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
  py::class_<PyVecEnv>(m, "VecEnv")
      .def(py::init<const std::string&, int>(), py::arg("id"), py::arg("n"))
      .def_property_readonly("num_envs", &PyVecEnv::num_envs)
      .def_property_readonly("obs_dim", [](const PyVecEnv& v) { return v.first().obs_dim(); })
      .def_property_readonly("act_dim", [](const PyVecEnv& v) { return v.first().act_dim(); })
      .def_property_readonly("low",
                             [](const PyVecEnv& v) { return to_array(v.first().action_low()); })
      .def_property_readonly("high",
                             [](const PyVecEnv& v) { return to_array(v.first().action_high()); })
      .def_property_readonly("time_limit", [](const PyVecEnv& v) { return v.first().time_limit(); })
      .def_property_readonly("id", [](const PyVecEnv& v) { return v.first().id(); })
      .def("reset", &PyVecEnv::reset, py::arg("seed") = py::none())
      .def("step", &PyVecEnv::step, py::arg("actions"));
}
