#include "rl/evaluate.hpp"

#include <filesystem>

#include "rl/run_files.hpp"
#include "rl/video.hpp"

namespace mdpo::rl {

namespace fs = std::filesystem;

// [-1, 1] -> the env's [low, high].
void to_env_action(const env::Env& e, const Matrix<float>& a, std::vector<double>& out) {
  for (int i = 0; i < e.act_dim(); ++i) {
    out[i] = to_bounds(a(0, i), e.action_low()[i], e.action_high()[i]);
  }
}

void to_row(const std::vector<double>& v, Matrix<float>& row) {
  for (std::size_t i = 0; i < v.size(); ++i)
    row(0, static_cast<Index>(i)) = static_cast<float>(v[i]);
}

std::vector<double> evaluate(Agent& agent, env::Env& e, int episodes, std::uint64_t seed,
                             const StepObserver& observe) {
  return evaluate_policy(agent.policy(), e, episodes, seed, observe);
}

std::vector<double> evaluate_policy(TanhGaussianPolicy<float>& policy, env::Env& e, int episodes,
                                    std::uint64_t seed, const StepObserver& observe) {
  Tape<float> tape;
  std::vector<double> returns;
  Matrix<float> obs(1, e.obs_dim()), action(1, e.act_dim()),
      eps = Matrix<float>::Zero(1, e.act_dim());
  std::vector<double> env_action(static_cast<std::size_t>(e.act_dim()));
  for (int k = 0; k < episodes; ++k) {
    to_row(k == 0 ? e.reset(seed) : e.reset(), obs);
    double ret = 0;
    if (observe) observe(k, 0, ret);
    for (int step = 1;; ++step) {
      policy_action(policy, tape, obs, eps, /*deterministic=*/true, action);
      to_env_action(e, action, env_action);
      const env::StepResult r = e.step(env_action.data());
      ret += r.reward;
      if (observe) observe(k, step, ret);
      if (r.terminated || r.truncated) break;
      to_row(e.obs(), obs);
    }
    returns.push_back(ret);
  }
  return returns;
}

namespace {

std::string policy_file_of(const std::string& path) {
  if (!fs::is_directory(path)) return path;
  return fs::exists(fs::path(path) / "policy.bin") ? (fs::path(path) / "policy.bin").string()
                                                   : (fs::path(path) / "checkpoint.bin").string();
}

// The policy an archive holds, rebuilt from its meta (checked first) and its parameters.
SavedPolicy policy_in(const nn::TensorArchive& a) {
  PolicyConfig pc;
  SavedPolicy saved;
  read_policy_meta(a, pc, saved.env_id);
  nn::Rng unused(0);
  saved.policy = TanhGaussianPolicy<float>(pc, unused);
  nn::load_parameters(a, "", saved.policy.parameters());
  return saved;
}

}  // namespace

SavedPolicy load_saved_policy(const std::string& path, bool check_env) {
  const std::string file = policy_file_of(path);
  SavedPolicy saved = policy_in(nn::TensorArchive::load(file));
  if (!check_env) return saved;
  const PolicyConfig& pc = saved.policy.config();
  auto e = env::make_env(saved.env_id);
  if (e->obs_dim() != pc.obs_dim || e->act_dim() != pc.act_dim) {
    throw nn::FormatError(file + ": the policy's sizes do not fit " + saved.env_id);
  }
  return saved;
}

void save_policy_file(const std::string& from, const std::string& to) {
  const nn::TensorArchive a = nn::TensorArchive::load(policy_file_of(from));
  const SavedPolicy saved = policy_in(a);  // checks everything before anything is written
  nn::TensorArchive out;
  nn::save_parameters(out, "", saved.policy.parameters());
  for (const std::string& name : a.names()) {
    if (name.rfind("meta.", 0) != 0) continue;
    if (name == "meta.obs_dim" || name == "meta.act_dim") {
      out.put_int(name, a.get_int(name));
    } else {
      out.put_string(name, a.get_string(name));
    }
  }
  out.save(to);
}

std::vector<double> evaluate_saved_policy(const std::string& path, int episodes, std::uint64_t seed,
                                          const VideoOptions* video) {
  SavedPolicy saved = load_saved_policy(path);
  auto e = env::make_env(saved.env_id);
  if (video && !video->files.empty())
    return evaluate_with_video(saved.policy, *e, episodes, seed, *video);
  return evaluate_policy(saved.policy, *e, episodes, seed);
}

}  // namespace mdpo::rl
