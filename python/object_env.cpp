#include "python/object_env.hpp"

#include <pybind11/numpy.h>

#include <cmath>
#include <stdexcept>

#include "nn/archive.hpp"

namespace py = pybind11;

namespace mdpo::python {

namespace {

// Copies a 1-D array of finite numbers into `out`, reusing its storage (every env step does
// this); else says what is wrong with it, for the caller's message.
const char* finite_into(py::handle h, std::vector<double>& out) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  if (!a || a.ndim() != 1) return "must be a 1-D array of numbers";
  out.assign(a.data(), a.data() + a.shape(0));
  for (double x : out) {
    if (!std::isfinite(x)) return "holds NaN or infinity";
  }
  return nullptr;
}

std::vector<double> finite_vector(py::handle h, const std::string& what) {
  std::vector<double> v;
  if (const char* problem = finite_into(h, v)) throw std::invalid_argument(what + " " + problem);
  return v;
}

}  // namespace

ObjectEnv::ObjectEnv(py::object env, std::string id) : env_(std::move(env)), id_(std::move(id)) {
  py::gil_scoped_acquire gil;
  const py::object obs_space = env_.attr("observation_space");
  const py::tuple shape = obs_space.attr("shape");
  if (shape.size() != 1) throw std::invalid_argument(id_ + ": the observation space must be 1-D");
  obs_dim_ = shape[0].cast<int>();
  const py::object act_space = env_.attr("action_space");
  low_ = finite_vector(act_space.attr("low"), id_ + ": action_space.low");
  high_ = finite_vector(act_space.attr("high"), id_ + ": action_space.high");
  if (obs_dim_ < 1 || low_.empty() || low_.size() != high_.size()) {
    throw std::invalid_argument(id_ +
                                ": the spaces must be non-empty Boxes with low and high of "
                                "one size");
  }
  for (std::size_t i = 0; i < low_.size(); ++i) {
    if (!(low_[i] < high_[i])) throw std::invalid_argument(id_ + ": action_space.low >= high");
  }
  const py::object spec = py::getattr(env_, "spec", py::none());
  if (!spec.is_none()) {
    const py::object steps = py::getattr(spec, "max_episode_steps", py::none());
    if (!steps.is_none()) time_limit_ = steps.cast<int>();
  }
  const py::object meta = py::getattr(env_, "metadata", py::none());
  if (py::isinstance<py::dict>(meta) && meta.contains("render_fps")) {
    const py::object fps = meta["render_fps"];
    if (!fps.is_none() && fps.cast<double>() > 0) dt_ = 1.0 / fps.cast<double>();
  }
  action_.resize(low_.size());
}

ObjectEnv::~ObjectEnv() {
  py::gil_scoped_acquire gil;  // the trainer ends without the GIL
  env_ = py::object();
}

void ObjectEnv::set_obs(py::handle o, const char* from) {
  if (const char* problem = finite_into(o, obs_)) {  // the message is built only on failure
    throw std::invalid_argument(id_ + ": the observation of " + from + " " + problem);
  }
  if (static_cast<int>(obs_.size()) != obs_dim_) {
    throw std::invalid_argument(id_ + ": " + from + " gave an observation of " +
                                std::to_string(obs_.size()) + " values, the space has " +
                                std::to_string(obs_dim_));
  }
}

const std::vector<double>& ObjectEnv::reset(std::optional<std::uint64_t> seed) {
  py::gil_scoped_acquire gil;
  const py::object r = seed ? env_.attr("reset")(py::arg("seed") = *seed) : env_.attr("reset")();
  if (!py::isinstance<py::tuple>(r) || py::len(r) != 2) {
    throw std::invalid_argument(id_ + ": reset() must return (observation, info)");
  }
  set_obs(r.cast<py::tuple>()[0], "reset()");
  steps_ = 0;
  return obs_;
}

env::StepResult ObjectEnv::step(const double* action) {
  py::gil_scoped_acquire gil;
  py::array_t<double> a(static_cast<py::ssize_t>(action_.size()));
  std::copy(action, action + action_.size(), a.mutable_data());
  const py::object r = env_.attr("step")(a);
  if (!py::isinstance<py::tuple>(r) || py::len(r) != 5) {
    throw std::invalid_argument(id_ +
                                ": step() must return (obs, reward, terminated, truncated, info)");
  }
  const py::tuple t = r.cast<py::tuple>();
  set_obs(t[0], "step()");
  env::StepResult s;
  s.reward = py::float_(t[1]).cast<double>();
  if (!std::isfinite(s.reward))
    throw std::invalid_argument(id_ + ": step() gave a reward of NaN or infinity");
  s.terminated = py::bool_(t[2]).cast<bool>();
  s.truncated = py::bool_(t[3]).cast<bool>();
  ++steps_;
  return s;
}

env::EnvState ObjectEnv::capture() const {
  py::gil_scoped_acquire gil;
  env::EnvState s;
  s.obs = obs_;
  s.steps = steps_;
  try {
    s.rng = py::module_::import("pickle").attr("dumps")(env_).cast<std::string>();
  } catch (const py::error_already_set&) {
    s.rng.clear();  // not picklable: the checkpoint holds no env, and restore says so
  }
  return s;
}

void ObjectEnv::restore(const env::EnvState& state) {
  py::gil_scoped_acquire gil;
  if (state.rng.empty()) {
    throw nn::FormatError("checkpoint: " + id_ +
                          " could not be pickled when the checkpoint was written, so its "
                          "episode cannot be resumed");
  }
  py::object copy = py::module_::import("pickle").attr("loads")(py::bytes(state.rng));
  if (static_cast<int>(state.obs.size()) != obs_dim_) {
    throw nn::FormatError("checkpoint: the observation has the wrong size for " + id_);
  }
  env_ = std::move(copy);
  obs_ = state.obs;
  steps_ = state.steps;
}

}  // namespace mdpo::python
