// The flag table of `mdpo train` (config_table.hpp): every setting's flag, help text, and how it
// reads and prints itself, with the names of the enumerated settings as flags and config.json
// spell them.
#include <string>

#include "rl/config_table.hpp"

namespace mdpo::rl {

namespace detail {

// The names of each enumerated setting, as flags and config.json spell them.
template <class E>
struct Named {
  E value;
  const char* name;
};
constexpr Named<Algo> kAlgos[] = {
    {Algo::kSac, "sac"}, {Algo::kMdpo, "mdpo"}, {Algo::kMdpoAuto, "mdpo-auto"}};
constexpr Named<Bregman> kBregmans[] = {{Bregman::kKl, "kl"}, {Bregman::kTsallis, "tsallis"}};
constexpr Named<Preset> kPresets[] = {{Preset::kNone, "none"},
                                      {Preset::kMdpoAutoReleased, "mdpo-auto-released"}};
constexpr Named<ad::Precision> kPrecisions[] = {{ad::Precision::fp32, "fp32"},
                                                {ad::Precision::bf16, "bf16"},
                                                {ad::Precision::bf16_backward, "bf16-backward"}};
constexpr Named<LogStdBound> kLogStdBounds[] = {{LogStdBound::kClamp, "clamp"},
                                                {LogStdBound::kTanh, "tanh"}};
constexpr Named<bool> kBools[] = {{true, "true"}, {false, "false"}};
constexpr Named<CoefLossForm> kCoefLosses[] = {{CoefLossForm::kLog, "log"},
                                               {CoefLossForm::kDirect, "direct"}};
constexpr Named<LogType> kLogTypes[] = {{LogType::kQLog, "q-log"}, {LogType::kLog, "log"}};
constexpr Named<PolicyQ> kPolicyQs[] = {{PolicyQ::kQ1, "q1"}, {PolicyQ::kMin, "min"}};
constexpr Named<TsallisEstimator> kEstimators[] = {{TsallisEstimator::kSample, "sample"},
                                                   {TsallisEstimator::kExact, "exact"}};
constexpr Named<bool> kExplorations[] = {{false, "stochastic"}, {true, "deterministic"}};

template <class E, std::size_t N>
const char* name_in(const Named<E> (&names)[N], E e) {
  for (const Named<E>& n : names) {
    if (n.value == e) return n.name;
  }
  return "?";
}

template <class E, std::size_t N>
bool find_in(const Named<E> (&names)[N], const std::string& v, E& e) {
  for (const Named<E>& n : names) {
    if (v == n.name) {
      e = n.value;
      return true;
    }
  }
  return false;
}

template <class E, std::size_t N>
E one_of(const char* flag, const std::string& v, const Named<E> (&names)[N]) {
  E e{};
  if (find_in(names, v, e)) return e;
  std::string list;
  for (const Named<E>& n : names) list += std::string(list.empty() ? "" : ", ") + n.name;
  bad_value(flag, "one of " + list, v);
}

#define MDPO_INT(field, flag, help)                                                      \
  {                                                                                      \
    flag, help, [](TrainConfig& c, const std::string& v) { c.field = to_int(flag, v); }, \
        [](const TrainConfig& c) { return std::to_string(c.field); }                     \
  }
#define MDPO_NUM(field, flag, help)                                                         \
  {                                                                                         \
    flag, help, [](TrainConfig& c, const std::string& v) { c.field = to_double(flag, v); }, \
        [](const TrainConfig& c) { return fmt(c.field); }                                   \
  }
#define MDPO_STR(field, flag, help)                                        \
  {                                                                        \
    flag, help, [](TrainConfig& c, const std::string& v) { c.field = v; }, \
        [](const TrainConfig& c) { return c.field; }, false, true, true    \
  }
#define MDPO_ENUM(field, flag, help, names)                                                     \
  {                                                                                             \
    flag, help, [](TrainConfig& c, const std::string& v) { c.field = one_of(flag, v, names); }, \
        [](const TrainConfig& c) { return std::string(name_in(names, c.field)); }, false, true, \
        true                                                                                    \
  }

std::string coef_text(const Coefficient& k) {
  if (!k.learned) return fmt(*k.value);
  return k.value ? "auto:" + fmt(*k.value) : "auto";
}

const std::vector<Flag>& flags() {
  static const std::vector<Flag> table = {
      MDPO_ENUM(algo, "algo", "algorithm: sac, mdpo (fixed lambda) or mdpo-auto (learned lambda)",
                kAlgos),
      MDPO_STR(env, "env", "Gym id of the task"),
      {"seed", "the seed every random stream derives from",
       [](TrainConfig& c, const std::string& v) {
         const std::int64_t s = to_int("seed", v);
         if (s < 0) bad_value("seed", "a non-negative integer", v);
         c.seed = static_cast<std::uint64_t>(s);
       },
       [](const TrainConfig& c) { return std::to_string(c.seed); }},
      MDPO_INT(total_timesteps, "total-timesteps", "environment steps to train for"),
      MDPO_INT(learning_starts, "learning-starts", "uniform random steps before the first update"),
      MDPO_INT(buffer_size, "buffer-size", "replay buffer capacity (transitions)"),
      MDPO_INT(batch_size, "batch-size", "transitions per gradient step"),
      MDPO_NUM(gamma, "gamma", "discount factor"),
      MDPO_NUM(tau, "tau", "Polyak coefficient of the target networks"),
      MDPO_NUM(policy_lr, "policy-lr", "Adam learning rate of the policy"),
      MDPO_NUM(q_lr, "q-lr", "Adam learning rate of the critics"),
      {"alpha", "SAC's entropy coefficient: a number, or auto[:init] (init 1.0)",
       [](TrainConfig& c, const std::string& v) { c.alpha = parse_coef("alpha", v); },
       [](const TrainConfig& c) { return coef_text(c.alpha); }, false, true, true},
      {"lambda",
       "MDPO's entropy coefficient: a number (mdpo), or auto[:init] (mdpo-auto; init 0.2, 1.0 in "
       "the released preset)",
       [](TrainConfig& c, const std::string& v) {
         c.lambda_.reset();  // "" (SAC's config.json): not given
         if (!v.empty()) c.lambda_ = parse_coef("lambda", v);
       },
       [](const TrainConfig& c) { return c.lambda_ ? coef_text(*c.lambda_) : std::string(); },
       false, true, true},
      MDPO_ENUM(bregman, "bregman", "mirror-descent divergence: kl (q = 1) or tsallis", kBregmans),
      MDPO_NUM(tsallis_q, "tsallis-q",
               "q of the Tsallis q-logarithm, in [1, 2] (with --bregman tsallis)"),
      MDPO_NUM(bregman_step, "bregman-step", "Bregman step size c = 1/t_k"),
      MDPO_ENUM(step_at_least_lambda, "bregman-step-at-least-lambda",
                "true: each update's c is max(--bregman-step, lambda), the largest step t_k = "
                "1/c with t_k lambda <= 1, under which the mirror-descent step contracts (a "
                "lambda above 2c makes it diverge: examples/results/auto_step_bound); false: c",
                kBools),
      MDPO_INT(old_policy_interval, "old-policy-interval",
               "m: gradient steps between copies of pi into pi_k"),
      MDPO_ENUM(log_type, "log-type",
                "MDPO's log-densities in l_q: q-log (the released MDPO code's: each action "
                "dimension's density floored at 1e-6, at every q) or log (plain, no floor: q = 1 "
                "only; the released MDPO-Auto code's, set by its preset)",
                kLogTypes),
      MDPO_ENUM(policy_q, "policy-q",
                "the critic MDPO's policy loss maximizes: q1 (Q1 alone, the released MDPO and "
                "MDPO-Auto code's) or min (min(Q1, Q2), SAC's actor's)",
                kPolicyQs),
      MDPO_ENUM(tsallis_estimator, "tsallis-estimator",
                "MDPO-Tsallis at q = 2: its l_2 terms at the policy's one sample (sample: the "
                "paper's and its code's) or their expectations in closed form (exact)",
                kEstimators),
      MDPO_NUM(policy_reg, "policy-reg",
               "MDPO's weight of the regularizer mean(mu^2) + mean(log_std^2) in the policy loss "
               "(the released code's 1e-3; 0: none)"),
      {"old-term-scale",
       "MDPO's factor on the old-policy term (lambda - c) l_q(pi_k): q (Eq. 7) or a number (the "
       "released MDPO-Auto code's 2, with --log-type log)",
       [](TrainConfig& c, const std::string& v) {
         c.old_term_scale = -1;  // q
         if (v == "q") return;
         c.old_term_scale = to_double("old-term-scale", v);
         if (!(c.old_term_scale >= 0)) bad_value("old-term-scale", "q or a non-negative number", v);
       },
       [](const TrainConfig& c) {
         return c.old_term_scale < 0 ? std::string("q") : fmt(c.old_term_scale);
       },
       false, true, true},
      MDPO_ENUM(deterministic_exploration, "exploration",
                "actions after the warm-up: stochastic (sampled from pi) or deterministic "
                "(tanh(mu): the released MDPO and MDPO-Auto code's)",
                kExplorations),
      MDPO_ENUM(timeout_terminal, "timeout-terminal",
                "true: a time-limit truncation counts as terminal (plain SB2 buffers, as in the "
                "released MDPO-Auto code); false: bootstrapped",
                kBools),
      MDPO_ENUM(preset, "preset",
                "none, or mdpo-auto-released (the released MDPO-Auto code's settings: "
                "--algo mdpo-auto --lambda auto:1 --old-policy-interval 1 --bregman-step 0.4 "
                "--bregman kl --log-type log --old-term-scale 2 --exploration deterministic "
                "--timeout-terminal true)",
                kPresets),
      MDPO_INT(threads, "threads", "threads of the gradient step's matrix products"),
      MDPO_ENUM(precision, "precision",
                "fp32, or bf16: matrix products take bfloat16 inputs and accumulate in float "
                "(needs AVX-512 BF16 or AMX; measured to slow SAC's learning on Walker2d, "
                "examples/results/bf16), or bf16-backward: only the gradients' products do "
                "(SAC and MDPO-Auto on Walker2d learn as in fp32, examples/results/bf16)",
                kPrecisions),
      MDPO_STR(run_dir, "run-dir", "output folder (default runs/{env}__{algo}__{seed}__{time})"),
      MDPO_INT(eval_freq, "eval-freq", "env steps between evaluations"),
      MDPO_INT(eval_episodes, "eval-episodes", "deterministic episodes per evaluation"),
      {"stop-at-return",
       "end the run at the first evaluation whose mean return reaches this (none: never)",
       [](TrainConfig& c, const std::string& v) {
         c.stop_at_return.reset();
         if (v != "none") c.stop_at_return = to_double("stop-at-return", v);
       },
       [](const TrainConfig& c) {
         return c.stop_at_return ? fmt(*c.stop_at_return) : std::string("none");
       },
       false, true, true},
      MDPO_INT(checkpoint_freq, "checkpoint-freq", "env steps between checkpoints"),
      MDPO_INT(keep_checkpoints, "keep-checkpoints",
               "also keep the last N checkpoints as RUN/checkpoint-<step>.bin (0: only "
               "checkpoint.bin, the latest)"),
      MDPO_INT(log_freq, "log-freq", "env steps between rows of progress.csv"),
      {"resume", "continue the run in --run-dir from its latest checkpoint",
       [](TrainConfig& c, const std::string& v) { c.resume = one_of("resume", v, kBools); },
       [](const TrainConfig& c) { return std::string(name_in(kBools, c.resume)); }, true, false},
      {"capture-video",
       "at each evaluation, also write its first episode to RUN/videos/step_<N>.mp4 (returns "
       "unchanged)",
       [](TrainConfig& c, const std::string& v) {
         c.capture_video = one_of("capture-video", v, kBools);
       },
       [](const TrainConfig& c) { return std::string(name_in(kBools, c.capture_video)); }, true},
      {"pause-at",
       "stop at this env step with a checkpoint and exit 0 as paused; --resume continues (0: "
       "never; not saved in config.json)",
       [](TrainConfig& c, const std::string& v) { c.pause_at = to_int("pause-at", v); },
       [](const TrainConfig& c) { return std::to_string(c.pause_at); }, false, false},
      {"probe-steps",
       "FROM:TO: the updates at these env steps write one row per sample of their batch to "
       "RUN/probe.csv (the critics, targets, log terms and the policy's sample: take a spike "
       "apart); not saved in config.json",
       [](TrainConfig& c, const std::string& v) {
         const auto colon = v.find(':');
         if (colon == std::string::npos) bad_value("probe-steps", "FROM:TO", v);
         c.probe_from = to_int("probe-steps", v.substr(0, colon));
         c.probe_to = to_int("probe-steps", v.substr(colon + 1));
         if (c.probe_from < 0 || c.probe_to < c.probe_from) bad_value("probe-steps", "FROM:TO", v);
       },
       [](const TrainConfig& c) {
         return std::to_string(c.probe_from) + ":" + std::to_string(c.probe_to);
       },
       false, false},
      {"hidden", "hidden layer sizes of every network, comma-separated",
       [](TrainConfig& c, const std::string& v) { c.hidden = parse_hidden(v); },
       [](const TrainConfig& c) { return hidden_text(c.hidden); }, false, true, true},
      MDPO_ENUM(log_std_bound, "log-std-bound",
                "clamp ([m, M], SB3) or tanh ([-5, M], CleanRL), m = --log-std-min, "
                "M = --log-std-max",
                kLogStdBounds),
      MDPO_NUM(log_std_max, "log-std-max", "the top of log sigma's range (SB3's and CleanRL's 2)"),
      MDPO_NUM(log_std_min, "log-std-min",
               "the bottom of log sigma's clamped range (SB3's -20; tanh's is CleanRL's -5)"),
      MDPO_NUM(mean_bound, "mean-bound",
               "clamp the policy's pre-squash mean to [-B, B] (rlkit's and CQL's 9, where tanh "
               "is +-1 in float32); 0: not clamped (SB3, the released MDPO code)"),
      MDPO_NUM(squash_eps, "squash-eps",
               "log pi's squash term: 0 takes the exact log(1 - tanh(u)^2); eps in (0, 1) takes "
               "log(1 - a^2 + eps), bounded by -log eps where tanh saturates (SB2, SB3 and the "
               "released MDPO code: 1e-6)"),
      MDPO_ENUM(coef_loss, "coef-loss",
                "entropy coefficient loss: log (-log c (log pi + H)) or direct", kCoefLosses),
  };
  return table;
}

const Flag& find_flag(const std::string& name) {
  for (const Flag& f : flags()) {
    if (name == f.name) return f;
  }
  throw UsageError("unknown flag --" + name + " (see mdpo train --help)");
}

}  // namespace detail

using namespace detail;

const char* name_of(Algo a) { return name_in(kAlgos, a); }
const char* name_of(LogStdBound b) { return name_in(kLogStdBounds, b); }
bool from_name(const std::string& name, Algo& a) { return find_in(kAlgos, name, a); }
bool from_name(const std::string& name, LogStdBound& b) { return find_in(kLogStdBounds, name, b); }

}  // namespace mdpo::rl
