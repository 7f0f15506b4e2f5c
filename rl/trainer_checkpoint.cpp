// The run's files: a new run's, a run started again from step 0, checkpoints and exact resume,
// the final policy. Every write is atomic (rl/run_files.hpp); a resume loads and checks the whole
// checkpoint before it touches a file.
#include <filesystem>
#include <string>

#include "rl/config.hpp"
#include "rl/trainer_run.hpp"

namespace mdpo::rl::detail {

namespace fs = std::filesystem;

void Trainer::begin() {
  files_.lock();  // first: the checks below and every write are this process's alone
  remove_stale_temporaries();
  if (c_.resume && !files_.has_checkpoint() && fs::exists(files_.path("config.json")) &&
      !fs::exists(files_.path("policy.bin"))) {
    // Stopped before its first checkpoint: nothing of it can be kept, and the same seed gives
    // the same run, so it starts again from step 0 with the settings it was started with.
    log_ << "no checkpoint in " << c_.run_dir << " yet: starting the run again from step 0\n";
    files_.restart(config_json(c_), agent_->coef_name(), static_cast<int>(c_.eval_episodes));
    obs_ = env_->reset(c_.seed);
  } else if (c_.resume) {
    resume();
  } else {
    files_.start(config_json(c_), agent_->coef_name(), static_cast<int>(c_.eval_episodes));
    obs_ = env_->reset(c_.seed);
  }
}

void Trainer::save_final() {
  checkpoint();
  nn::TensorArchive p;
  nn::save_parameters(p, "", agent_->policy().parameters());
  put_policy_meta(p, c_, env_->obs_dim(), env_->act_dim());
  files_.save_policy(p);
}

// A kill inside an atomic write leaves its temporary file (name.tmp.<pid>) behind, in the run
// folder or in its videos.
void Trainer::remove_stale_temporaries() {
  for (const std::string& dir : {c_.run_dir, files_.path("videos")}) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.path().filename().string().find(".tmp.") != std::string::npos) fs::remove(e.path(), ec);
    }
  }
}

// The loop's random streams, by their names in the checkpoint.
std::array<std::pair<const char*, nn::Rng*>, 3> Trainer::rngs() {
  return {{{"explore", &explore_}, {"replay", &replay_}, {"update_noise", &noise_}}};
}

void Trainer::checkpoint() {
  nn::TensorArchive a;
  agent_->save(a);
  // A step can leave a parameter non-finite before any loss shows it: such a state is never
  // written over the last good checkpoint.
  for (const std::string& name : a.names()) {
    if (!a.all_finite(name)) {
      throw Diverged("step " + std::to_string(k_.step) + ": the parameter " + name +
                     " is nan or infinite; stopped (" + kept_checkpoint() + ")");
    }
  }
  buffer_.save(a, "replay");
  save_env_state(a, "env", env_->capture());
  for (auto [name, rng] : rngs()) save_rng(a, std::string("rng.") + name, *rng);
  k_.save(a);
  a.put("obs", Matrix<double>(Eigen::Map<const Matrix<double>>(obs_.data(), 1,
                                                               static_cast<Index>(obs_.size()))));
  Matrix<double> last(1, static_cast<Index>(last_eval_.size()));
  for (std::size_t i = 0; i < last_eval_.size(); ++i)
    last(0, static_cast<Index>(i)) = last_eval_[i];
  a.put("last_eval", last);
  a.put<double>("time_s", Matrix<double>::Constant(1, 1, elapsed_before_ + elapsed()));
  put_policy_meta(a, c_, env_->obs_dim(), env_->act_dim());
  files_.save_checkpoint(a);  // records the CSV lengths and renames into place
  last_checkpoint_step_ = k_.step;
  if (c_.keep_checkpoints > 0) files_.keep_checkpoint(k_.step, c_.keep_checkpoints);
}

void Trainer::resume() {
  nn::TensorArchive a = files_.load_checkpoint();
  check_policy_meta(a, c_, env_->obs_dim(), env_->act_dim());
  agent_->load(a);
  buffer_.load(a, "replay");
  env_->restore(load_env_state(a, "env"));
  for (auto [name, rng] : rngs()) rng->set_state(load_rng(a, std::string("rng.") + name));
  k_.load(a, c_.total_timesteps, c_.eval_freq);
  if (a.get_int("env.steps") > k_.step) {
    throw nn::FormatError("checkpoint: env.steps exceeds the run's step");
  }
  Matrix<double> o(1, env_->obs_dim());
  a.get("obs", o);
  if (!o.allFinite()) throw nn::FormatError("checkpoint: the observation holds NaN or infinity");
  obs_.assign(o.data(), o.data() + o.size());
  Matrix<double> last(1, k_.evals > 0 ? c_.eval_episodes : 0);
  a.check_finite<double>("last_eval", last.rows(), last.cols());
  a.get("last_eval", last);
  last_eval_.assign(last.data(), last.data() + last.size());
  Matrix<double> time(1, 1);
  a.get("time_s", time);
  elapsed_before_ = time(0);
  files_.cut_to_checkpoint(a);  // everything loaded: only now are the files touched
  last_checkpoint_step_ = k_.step;
  if (c_.config_changed) nn::write_file_atomic(files_.path("config.json"), config_json(c_));
  log_ << "resuming " << c_.run_dir << " at step " << k_.step << "\n";
}

}  // namespace mdpo::rl::detail
