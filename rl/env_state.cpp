#include "rl/env_state.hpp"

#include <limits>
#include <vector>

namespace mdpo::rl {

using ad::Index;
using ad::Matrix;

namespace {

// Every quantity of a saved env state is finite (a crafted infinity in env.before ran on to a
// NaN loss seven steps later; scripts/robustness).
std::vector<double> vec(const nn::TensorArchive& a, const std::string& name) {
  const auto [rows, cols] = a.shape(name);
  a.check_finite<double>(name, rows, cols);
  Matrix<double> m(rows, cols);
  a.get(name, m);
  return {m.data(), m.data() + m.size()};
}

void put_vec(nn::TensorArchive& a, const std::string& name, const std::vector<double>& v) {
  a.put(name, Matrix<double>(
                  Eigen::Map<const Matrix<double>>(v.data(), 1, static_cast<Index>(v.size()))));
}

}  // namespace

void save_env_state(nn::TensorArchive& a, const std::string& p, const env::EnvState& s) {
  put_vec(a, p + ".qpos", s.qpos);
  put_vec(a, p + ".qvel", s.qvel);
  put_vec(a, p + ".act", s.act);
  put_vec(a, p + ".ctrl", s.ctrl);
  put_vec(a, p + ".qacc_warmstart", s.qacc_warmstart);
  put_vec(a, p + ".time", {s.time});
  a.put_int(p + ".steps", s.steps);
  a.put_string(p + ".rng", s.rng);
  put_vec(a, p + ".obs", s.obs);
  put_vec(a, p + ".before", {s.before});
}

env::EnvState load_env_state(const nn::TensorArchive& a, const std::string& p) {
  env::EnvState s;
  s.qpos = vec(a, p + ".qpos");
  s.qvel = vec(a, p + ".qvel");
  s.act = vec(a, p + ".act");
  s.ctrl = vec(a, p + ".ctrl");
  s.qacc_warmstart = vec(a, p + ".qacc_warmstart");
  const std::vector<double> t = vec(a, p + ".time");
  s.time = t.empty() ? 0 : t[0];
  const std::int64_t steps = a.get_int(p + ".steps");
  if (steps < 0 || steps > std::numeric_limits<int>::max()) {
    throw nn::FormatError("checkpoint: " + p + ".steps out of range");
  }
  s.steps = static_cast<int>(steps);
  s.rng = a.get_string(p + ".rng");
  s.obs = vec(a, p + ".obs");
  const std::vector<double> before = vec(a, p + ".before");
  s.before = before.empty() ? 0 : before[0];
  return s;
}

}  // namespace mdpo::rl
