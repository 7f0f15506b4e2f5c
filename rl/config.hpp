// Every setting of `mdpo train`, its flag (CleanRL/SB3 names), default and help, in one table;
// the same keys in a JSON config file; presets.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "autodiff/gemm.hpp"
#include "rl/algorithms.hpp"

namespace mdpo::rl {

// Bad flags, values or config keys: the message is the one line to print (exit status 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Algo { kSac, kMdpo, kMdpoAuto };
enum class Bregman { kKl, kTsallis };
enum class Preset { kNone, kMdpoAutoReleased };

// An entropy coefficient as its flag gives it: learned ("auto", "auto:0.25") or fixed ("0.2").
// value: the fixed value, or the initial one; none: the default (initial_coef).
struct Coefficient {
  bool learned = true;
  std::optional<double> value;
  bool operator==(const Coefficient& o) const { return learned == o.learned && value == o.value; }
};

// Every setting, typed: each flag is parsed once, into its field, when it is read.
struct TrainConfig {
  Algo algo = Algo::kMdpoAuto;
  std::string env = "Walker2d-v4";
  std::uint64_t seed = 0;
  std::int64_t total_timesteps = 1'000'000;
  std::int64_t learning_starts = 10'000;
  std::int64_t buffer_size = 1'000'000;
  std::int64_t batch_size = 256;
  double gamma = 0.99;
  double tau = 0.005;
  double policy_lr = 3e-4;
  double q_lr = 3e-4;
  Coefficient alpha;                   // SAC's
  std::optional<Coefficient> lambda_;  // MDPO's; none: 0.2 for mdpo, auto for mdpo-auto (finalize)
  Bregman bregman = Bregman::kKl;
  double tsallis_q = 2.0;                   // q with --bregman tsallis
  double bregman_step = 0.4;                // c = 1/t_k
  bool step_at_least_lambda = false;        // c_k = max(c, lambda): t_k lambda <= 1
  std::int64_t old_policy_interval = 1000;  // m
  double policy_reg = 1e-3;  // MDPO: weight of mean(mu^2) + mean(log_std^2) (the released code's)
  Preset preset = Preset::kNone;
  std::int64_t threads = 1;
  ad::Precision precision = ad::Precision::fp32;  // of the matrix products' inputs
  std::string run_dir;                            // default runs/{env}__{algo}__{seed}__{time}
  std::int64_t eval_freq = 5000;
  std::int64_t eval_episodes = 10;
  // End the run (finished, policy.bin written) at the first evaluation whose mean return reaches
  // this: SB3's StopTrainingOnRewardThreshold. "none": train for total_timesteps.
  std::optional<double> stop_at_return;
  std::int64_t checkpoint_freq = 50'000;
  // Besides checkpoint.bin, keep the last N checkpoints as checkpoint-<step>.bin (0: none), to
  // take a divergence apart from shortly before it.
  std::int64_t keep_checkpoints = 0;
  std::int64_t log_freq = 1000;
  bool resume = false;
  bool capture_video = false;  // videos of the evaluations' first episodes (RUN/videos/)
  // Not a setting (never saved, so a resumed run goes on to total_timesteps): stop at this
  // step with a checkpoint and exit 0 as paused; 0 = never. Staged sweeps use it.
  std::int64_t pause_at = 0;
  // Not a setting either: the env steps FROM:TO whose updates write one row per sample of their
  // batch to RUN/probe.csv (rl/diagnostics.hpp); 0:0 = none.
  std::int64_t probe_from = 0, probe_to = 0;
  std::vector<Index> hidden = {256, 256};
  LogStdBound log_std_bound = LogStdBound::kClamp;
  double squash_eps = 0;     // of log pi's squash term: 0 exact, else log(1 - a^2 + eps)
  double mean_bound = 0;     // the policy's pre-squash mean clamped to [-b, b]; 0: not clamped
  double log_std_max = 2;    // the top of log sigma's range
  double log_std_min = -20;  // the bottom of log sigma's clamped range (SB3's)
  CoefLossForm coef_loss = CoefLossForm::kLog;
  LogType log_type = LogType::kQLog;  // MDPO's l_q: floored q-log (its code) or plain log
  PolicyQ policy_q = PolicyQ::kQ1;    // MDPO's policy loss: Q1 (its code) or min(Q1, Q2) (SAC's)
  TsallisEstimator tsallis_estimator = TsallisEstimator::kSample;  // MDPO-Tsallis q = 2's l_2
  // Set by presets (no flag): the released code's behaviour.
  bool deterministic_exploration = false;
  bool timeout_terminal = false;
  double old_term_scale = -1;  // < 0: equal to the q of the q-logarithm
  // The flags and config keys given (not saved): a preset refuses those that ask otherwise.
  std::vector<std::string> given;
  // Settings changed when the run was resumed ("key: old -> new"), kept in config.json.
  std::vector<std::string> resume_changes;
  bool config_changed = false;  // this resume changed a setting: config.json is rewritten
};

// Parses `mdpo train` arguments (after "train"): --flag value or --flag=value; --config FILE
// is read first, flags override it. Throws UsageError.
TrainConfig parse_train_args(const std::vector<std::string>& args);
std::string train_help();

// Reads a JSON object of flag names (without --) to values into c. The second form reads the
// text itself; origin starts every error message ("--config FILE").
void apply_config_file(const std::string& path, TrainConfig& c);
void apply_config_json(const std::string& text, const std::string& origin, TrainConfig& c);
// Every effective setting as JSON.
std::string config_json(const TrainConfig& c);

// For --resume: the settings of the run (saved) against those with the flags given now. Only
// total-timesteps, threads, checkpoint-freq and capture-video may change (they change neither
// the run's training nor its CSVs); any other difference is a UsageError naming each key with both
// values. Records the allowed changes in now.resume_changes.
void check_resume_changes(const TrainConfig& saved, TrainConfig& now);

// Settings that are legal but probably not meant (a run that learns nothing): one line each.
std::vector<std::string> warnings(const TrainConfig& c);

// Checks ranges and applies the defaults that depend on other flags and the preset; throws
// UsageError.
void finalize(TrainConfig& c);
// `mdpo train`'s settings from its arguments: parsed, with --resume the run's config.json first
// and the flags given now over it (check_resume_changes), the default run folder
// (runs/{env}__{algo}__{seed}__{time}) if none is given, finalized. Throws UsageError.
TrainConfig train_config(const std::vector<std::string>& args);

// The decisions a finalized config implies (config.cpp, beside the flag table): the entropy
// coefficient's initial (or fixed) value, the q of the q-logarithm, and the factor on the
// old-policy term.
double initial_coef(const TrainConfig& c);
double q_log_q(const TrainConfig& c);
double old_term_scale(const TrainConfig& c);

// The agent's settings for an environment with these sizes: a projection of c.
AgentConfig agent_config(const TrainConfig& c, Index obs_dim, Index act_dim);

// The names flags, config.json and policy files give the enumerated settings; from_name is false
// for a name not in the set.
const char* name_of(Algo a);
const char* name_of(LogStdBound b);
bool from_name(const std::string& name, Algo& a);
bool from_name(const std::string& name, LogStdBound& b);
// "256,256": positive sizes, comma-separated; throws UsageError naming --hidden.
std::vector<Index> parse_hidden(const std::string& v);
std::string hidden_text(const std::vector<Index>& h);

}  // namespace mdpo::rl
