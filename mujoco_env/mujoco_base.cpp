#include "mujoco_env/mujoco_base.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "mujoco_env/embedded_models.hpp"

namespace mdpo::env {

namespace {

// MuJoCo's default handler prints, waits for Enter and exits; a library must not.
void throw_error(const char* msg) { throw std::runtime_error(std::string("MuJoCo error: ") + msg); }
void ignore_warning(const char*) {}  // warnings are reported through d->warning per step

std::shared_ptr<const mjModel> own(mjModel* m) {
  return std::shared_ptr<const mjModel>(
      m, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
}

std::shared_ptr<const mjModel> compile(const std::string& name, const mjVFS* vfs) {
  install_mujoco_error_handler();
  char error[1000] = "";
  mjModel* m = mj_loadXML(name.c_str(), vfs, error, sizeof error);
  if (!m) throw std::runtime_error(name + ": cannot load model: " + error);
  return own(m);
}

int bad_state_warnings(const mjData* d) {
  return d->warning[mjWARN_BADQPOS].number + d->warning[mjWARN_BADQVEL].number +
         d->warning[mjWARN_BADQACC].number;
}

}  // namespace

void install_mujoco_error_handler() {
  mju_user_error = throw_error;
  mju_user_warning = ignore_warning;
}

std::shared_ptr<const mjModel> embedded_model(const std::string& file) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const mjModel>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(file); it != cache.end()) return it->second;
  const std::string* xml = nullptr;
  for (const EmbeddedModel& e : embedded_models()) {
    if (file == e.file) xml = &e.xml;
  }
  if (!xml) throw std::invalid_argument("no embedded model named " + file);
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB of file-name slots: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml->size())) != 0) {
    throw std::runtime_error(file + ": cannot place the model in MuJoCo's virtual file system");
  }
  const int i = mj_findFileVFS(vfs.get(), file.c_str());
  std::memcpy(vfs->filedata[i], xml->data(), xml->size());
  std::shared_ptr<const mjModel> m;
  try {
    m = compile(file, vfs.get());
  } catch (...) {
    mj_deleteVFS(vfs.get());
    throw;
  }
  mj_deleteVFS(vfs.get());
  return cache[file] = m;
}

std::shared_ptr<const mjModel> load_model_file(const std::string& path) {
  return compile(path, nullptr);
}

MujocoEnv::MujocoEnv(TaskConfig config, std::shared_ptr<const mjModel> model, int obs_dim)
    : config_(std::move(config)),
      model_(std::move(model)),
      obs_(static_cast<std::size_t>(obs_dim)) {
  install_mujoco_error_handler();
  data_ = mj_makeData(model_.get());
  if (!data_) throw std::runtime_error(config_.id + ": cannot allocate mjData");
  for (int i = 0; i < model_->nu; ++i) {
    low_.push_back(model_->actuator_ctrlrange[2 * i]);
    high_.push_back(model_->actuator_ctrlrange[2 * i + 1]);
  }
}

MujocoEnv::~MujocoEnv() { mj_deleteData(data_); }

double MujocoEnv::uniform(double lo, double hi) {
  const double u = static_cast<double>(rng_() >> 11) * 0x1.0p-53;  // [0, 1), 53 bits
  return lo + (hi - lo) * u;
}

double MujocoEnv::normal() {
  // Box-Muller on two uniforms (std::normal_distribution differs between standard libraries).
  const double u1 = 1.0 - uniform(0.0, 1.0), u2 = uniform(0.0, 1.0);  // u1 in (0, 1]
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

void MujocoEnv::add_uniform_normal_noise(double* qpos, double* qvel, double scale) {
  for (int i = 0; i < model_->nq; ++i) qpos[i] += uniform(-scale, scale);
  for (int i = 0; i < model_->nv; ++i) qvel[i] += scale * normal();
}

void MujocoEnv::add_uniform_noise(double* qpos, double* qvel, double scale) {
  for (int i = 0; i < model_->nq; ++i) qpos[i] += uniform(-scale, scale);
  for (int i = 0; i < model_->nv; ++i) qvel[i] += uniform(-scale, scale);
}

const std::vector<double>& MujocoEnv::reset(std::optional<std::uint64_t> seed) {
  if (seed) rng_.seed(*seed);
  const mjModel* m = model_.get();
  mj_resetData(m, data_);  // qpos = qpos0, everything else zero
  reset_noise(data_->qpos, data_->qvel);
  mj_forward(m, data_);  // Gym's set_state
  steps_ = 0;
  observe(obs_);
  return obs_;
}

StepResult MujocoEnv::step(const double* action) {
  const mjModel* m = model_.get();
  for (int i = 0; i < m->nu; ++i) {
    if (!std::isfinite(action[i])) {
      std::ostringstream s;
      s << config_.id << ": action[" << i << "] is " << action[i] << " (actions must be finite)";
      throw std::invalid_argument(s.str());
    }
  }
  std::copy(action, action + m->nu, data_->ctrl);  // not clipped: MuJoCo clamps internally
  const double before = restored_before_ ? *restored_before_ : pre_step();
  restored_before_.reset();
  const int warnings = bad_state_warnings(data_);
  for (int k = 0; k < config_.frame_skip; ++k) mj_step(m, data_);
  mj_rnePostConstraint(m, data_);  // cacc, cfrc_int, cfrc_ext, as Gym v4 after stepping
  observe(obs_);
  StepResult r = evaluate(action, before);
  r.unstable = bad_state_warnings(data_) != warnings;
  r.truncated = ++steps_ >= config_.time_limit;
  return r;
}

EnvState MujocoEnv::capture() const {
  const mjModel* m = model_.get();
  EnvState s;
  s.qpos.assign(data_->qpos, data_->qpos + m->nq);
  s.qvel.assign(data_->qvel, data_->qvel + m->nv);
  s.act.assign(data_->act, data_->act + m->na);
  s.ctrl.assign(data_->ctrl, data_->ctrl + m->nu);
  s.qacc_warmstart.assign(data_->qacc_warmstart, data_->qacc_warmstart + m->nv);
  s.time = data_->time;
  s.steps = steps_;
  std::ostringstream rng;
  rng << rng_;
  s.rng = rng.str();
  s.obs = obs_;
  s.before = restored_before_ ? *restored_before_ : pre_step();
  return s;
}

void MujocoEnv::restore(const EnvState& s) {
  const mjModel* m = model_.get();
  if (s.qpos.size() != static_cast<std::size_t>(m->nq) ||
      s.qvel.size() != static_cast<std::size_t>(m->nv) ||
      s.act.size() != static_cast<std::size_t>(m->na) ||
      s.ctrl.size() != static_cast<std::size_t>(m->nu) ||
      s.qacc_warmstart.size() != static_cast<std::size_t>(m->nv) || s.obs.size() != obs_.size()) {
    throw std::invalid_argument(config_.id + ": the saved state does not fit this model");
  }
  std::istringstream rng(s.rng);
  std::mt19937_64 restored;
  if (!(rng >> restored))
    throw std::invalid_argument(config_.id + ": the saved RNG state is corrupt");
  mj_resetData(m, data_);
  std::copy(s.qpos.begin(), s.qpos.end(), data_->qpos);
  std::copy(s.qvel.begin(), s.qvel.end(), data_->qvel);
  std::copy(s.act.begin(), s.act.end(), data_->act);
  std::copy(s.ctrl.begin(), s.ctrl.end(), data_->ctrl);
  std::copy(s.qacc_warmstart.begin(), s.qacc_warmstart.end(), data_->qacc_warmstart);
  data_->time = s.time;
  // The derived quantities (xpos, contacts, ...) of a captured state were computed inside the
  // last mj_step; mj_forward recomputes them from the restored state, which the next mj_step
  // does anyway, so the continuation is the same.
  mj_forward(m, data_);
  mj_rnePostConstraint(m, data_);
  // mj_forward wrote its own solution into the solver's warm start, and normalized free and
  // ball joints' quaternions in qpos in place (not idempotent in floating point: normalizing
  // twice differs in the last bit, measured on Ant); the captured values are what the next
  // step started from.
  std::copy(s.qacc_warmstart.begin(), s.qacc_warmstart.end(), data_->qacc_warmstart);
  std::copy(s.qpos.begin(), s.qpos.end(), data_->qpos);
  rng_ = restored;
  steps_ = s.steps;
  obs_ = s.obs;
  restored_before_ = s.before;
}

double ctrl_cost(const double* action, int n, double weight) {
  double s = 0;
  for (int i = 0; i < n; ++i) s += action[i] * action[i];
  return weight * s;
}

double* positions_and_velocities(const mjModel* m, const mjData* d, std::vector<double>& obs,
                                 int start, double clip) {
  double* out = std::copy(d->qpos + start, d->qpos + m->nq, obs.data());
  return copy_clipped(d->qvel, m->nv, -clip, clip, out);
}

double mass_centre_x(const mjModel* m, const mjData* d) {
  double mass = 0, x = 0;
  for (int b = 0; b < m->nbody; ++b) {
    mass += m->body_mass[b];
    x += m->body_mass[b] * d->xipos[3 * b];
  }
  return x / mass;
}

double* copy_clipped(const double* v, int n, double lo, double hi, double* out) {
  for (int i = 0; i < n; ++i) *out++ = std::clamp(v[i], lo, hi);
  return out;
}

}  // namespace mdpo::env
