// `mdpo train` flags and config files: defaults, parsing, one-line errors, presets.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "rl/config.hpp"

namespace mdpo::rl {
namespace {

TrainConfig parse(std::vector<std::string> args) {
  TrainConfig c = parse_train_args(args);
  finalize(c);
  return c;
}

std::string error_of(std::vector<std::string> args) {
  try {
    parse(args);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/mdpo_test_" + name;
  std::ofstream(path) << text;
  return path;
}

TEST_CASE("config: no flags train MDPO-Auto on Walker2d-v4 with seed 0 and the paper's settings") {
  TrainConfig c = parse({});
  CHECK(c.algo == Algo::kMdpoAuto);
  CHECK(c.env == "Walker2d-v4");
  CHECK(c.seed == 0);
  CHECK(c.learning_starts == 10000);
  CHECK(c.buffer_size == 1000000);
  CHECK(c.batch_size == 256);
  CHECK(c.eval_freq == 5000);
  CHECK(c.eval_episodes == 10);
  AgentConfig a = agent_config(c, 17, 6);
  CHECK(a.auto_coef);
  CHECK(a.coef_init == 0.2);
  CHECK(a.bregman_step == 0.4);
  CHECK(a.tsallis_q == 1.0);
  CHECK(a.old_policy_interval == 1000);
  CHECK(a.hidden == std::vector<Index>{256, 256});
  CHECK(a.log_type == LogType::kQLog);
  CHECK_FALSE(c.deterministic_exploration);
}

TEST_CASE("config: flags with a space or '=', coefficient forms, Tsallis") {
  TrainConfig c = parse({"--algo", "sac", "--alpha=0.1", "--seed", "3", "--env=Hopper-v4"});
  CHECK(c.seed == 3);
  CHECK(c.env == "Hopper-v4");
  AgentConfig a = agent_config(c, 11, 3);
  CHECK_FALSE(a.auto_coef);
  CHECK(a.coef_init == 0.1);
  a = agent_config(parse({"--algo", "sac", "--alpha", "auto:0.5"}), 11, 3);
  CHECK(a.auto_coef);
  CHECK(a.coef_init == 0.5);
  a = agent_config(parse({"--algo", "mdpo", "--bregman", "tsallis", "--tsallis-q", "1.5"}), 11, 3);
  CHECK_FALSE(a.auto_coef);
  CHECK(a.coef_init == 0.2);
  CHECK(a.tsallis_q == 1.5);
  CHECK(a.old_term_scale == 1.5);
}

TEST_CASE("config: the released-code preset") {
  TrainConfig c = parse({"--preset", "mdpo-auto-released"});
  AgentConfig a = agent_config(c, 17, 6);
  CHECK(a.old_policy_interval == 1);
  CHECK(a.bregman_step == 0.4);
  CHECK(a.tsallis_q == 1.0);
  CHECK(a.old_term_scale == 2.0);
  CHECK(a.coef_init == 1.0);
  CHECK(c.deterministic_exploration);
  CHECK(c.timeout_terminal);
  CHECK(a.log_type == LogType::kLog);
  CHECK(error_of({"--algo", "sac", "--preset", "mdpo-auto-released"}) ==
        "--preset mdpo-auto-released: needs --algo mdpo-auto");
}

TEST_CASE("config: the preset's settings are flags too: spelled out, they make the same run") {
  const TrainConfig preset = parse({"--preset", "mdpo-auto-released"});
  TrainConfig spelled =
      parse({"--lambda", "auto:1", "--old-policy-interval", "1", "--bregman-step", "0.4",
             "--bregman", "kl", "--log-type", "log", "--old-term-scale", "2", "--exploration",
             "deterministic", "--timeout-terminal", "true"});
  CHECK(agent_config(spelled, 17, 6).coef_init == agent_config(preset, 17, 6).coef_init);
  // Named otherwise, the same: the preset's lambda "auto" starts at 1 too.
  spelled.preset = Preset::kMdpoAutoReleased;
  spelled.lambda_ = preset.lambda_;
  CHECK(config_json(spelled) == config_json(preset));
  // One setting changed, e.g. the ablation's stochastic exploration: only it differs.
  const TrainConfig stochastic =
      parse({"--lambda", "auto:1", "--old-policy-interval", "1", "--log-type", "log",
             "--old-term-scale", "2", "--timeout-terminal", "true"});
  CHECK_FALSE(stochastic.deterministic_exploration);
  CHECK(stochastic.timeout_terminal);
  CHECK(agent_config(stochastic, 17, 6).old_term_scale == 2.0);
  CHECK(agent_config(parse({}), 17, 6).old_term_scale == 1.0);  // q of KL
  CHECK(agent_config(parse({"--algo", "mdpo", "--bregman", "tsallis", "--old-term-scale", "q"}), 17,
                     6)
            .old_term_scale == 2.0);  // q = --tsallis-q's default, 2
  CHECK(error_of({"--old-term-scale", "-1"}) ==
        "--old-term-scale: expected q or a non-negative number, got '-1'");
  CHECK(error_of({"--exploration", "noisy"}).find("--exploration") == 0);
  CHECK(error_of({"--preset", "mdpo-auto-released", "--old-term-scale", "1"}) ==
        "--preset mdpo-auto-released sets --old-term-scale 2; drop the other value given");
  // A value the preset would override is refused even when it is the default's...
  CHECK(error_of({"--preset", "mdpo-auto-released", "--exploration", "stochastic"}) ==
        "--preset mdpo-auto-released sets --exploration deterministic; drop the other value given");
  CHECK(error_of({"--old-policy-interval", "1000", "--preset", "mdpo-auto-released"}) ==
        "--preset mdpo-auto-released sets --old-policy-interval 1; drop the other value given");
  // ...and from a config file too; the preset's own values may be given.
  const std::string file = write_temp("preset.json", R"({"old-policy-interval": 1000})");
  CHECK(error_of({"--config", file, "--preset", "mdpo-auto-released"}) ==
        "--preset mdpo-auto-released sets --old-policy-interval 1; drop the other value given");
  CHECK(parse({"--preset", "mdpo-auto-released", "--old-policy-interval", "1", "--exploration",
               "deterministic", "--tsallis-q", "2"})
            .deterministic_exploration);
  CHECK(error_of({"--algo", "sac", "--old-term-scale", "2"}).find("not SAC's") !=
        std::string::npos);
}

TEST_CASE("config: --bregman-step-at-least-lambda reaches the agent, is MDPO's, and is saved") {
  CHECK_FALSE(agent_config(parse({}), 17, 6).step_at_least_lambda);
  CHECK(
      agent_config(parse({"--bregman-step-at-least-lambda", "true"}), 17, 6).step_at_least_lambda);
  CHECK(error_of({"--bregman-step-at-least-lambda", "yes"}) ==
        "--bregman-step-at-least-lambda: expected one of true, false, got 'yes'");
  CHECK(error_of({"--algo", "sac", "--bregman-step-at-least-lambda", "true"}).find("not SAC's") !=
        std::string::npos);
  CHECK(config_json(parse({"--bregman-step-at-least-lambda", "true"}))
            .find("\"bregman-step-at-least-lambda\": \"true\"") != std::string::npos);
}

TEST_CASE("config: --policy-q reaches the agent, is MDPO's, and is saved") {
  CHECK(agent_config(parse({}), 17, 6).policy_q == PolicyQ::kQ1);
  CHECK(agent_config(parse({"--policy-q", "min"}), 17, 6).policy_q == PolicyQ::kMin);
  CHECK(error_of({"--policy-q", "q2"}) == "--policy-q: expected one of q1, min, got 'q2'");
  CHECK(error_of({"--algo", "sac", "--policy-q", "min"}).find("not SAC's") != std::string::npos);
  CHECK(config_json(parse({"--policy-q", "min"})).find("\"policy-q\": \"min\"") !=
        std::string::npos);
}

TEST_CASE("config: --log-type, and the runs written before it resume as they began") {
  CHECK(agent_config(parse({"--log-type", "log"}), 17, 6).log_type == LogType::kLog);
  CHECK(error_of({"--algo", "mdpo", "--bregman", "tsallis", "--log-type", "log"}) ==
        "--log-type log: is the plain log-density, for --bregman kl only (tsallis needs q-log)");
  CHECK(error_of({"--algo", "sac", "--log-type", "log"}).find("MDPO's settings") !=
        std::string::npos);
  CHECK(error_of({"--log-type", "ln"}) == "--log-type: expected one of q-log, log, got 'ln'");
  // A run's config.json from before the flag: plain log at q = 1, the q-log otherwise.
  for (const auto& [bregman, want] :
       {std::pair{"kl", LogType::kLog}, {"tsallis", LogType::kQLog}}) {
    TrainConfig c;
    apply_config_json(
        std::string(R"({"settings": {"algo": "mdpo", "lambda": "0.2", "bregman": ")") + bregman +
            R"("}})",
        "old run", c);
    finalize(c);
    CHECK(c.log_type == want);
  }
  TrainConfig c;  // a config file (not a run's) without the key takes the default
  apply_config_json(R"({"algo": "mdpo", "lambda": "0.2"})", "file", c);
  CHECK(c.log_type == LogType::kQLog);
  // config.json written now keeps the setting, and reads back to it.
  TrainConfig back;
  apply_config_json(config_json(parse({"--log-type", "log"})), "run", back);
  CHECK(back.log_type == LogType::kLog);
}

TEST_CASE("config: --squash-eps reaches the policy of every algorithm") {
  for (const char* algo : {"sac", "mdpo", "mdpo-auto"}) {
    CHECK(agent_config(parse({"--algo", algo, "--squash-eps", "1e-6"}), 17, 6).squash_eps == 1e-6);
  }
  CHECK(agent_config(parse({}), 17, 6).squash_eps == 0);
  CHECK(error_of({"--squash-eps", "-1e-6"}) == "--squash-eps: must be in [0, 1)");
  CHECK(error_of({"--squash-eps", "1"}) == "--squash-eps: must be in [0, 1)");
  CHECK(error_of({"--squash-eps", "x"}) == "--squash-eps: expected a finite number, got 'x'");
  TrainConfig back;  // config.json keeps it; one without the key (older runs) is exact
  apply_config_json(config_json(parse({"--squash-eps", "1e-6"})), "run", back);
  CHECK(back.squash_eps == 1e-6);
  TrainConfig old;
  apply_config_json(R"({"settings": {"algo": "sac"}})", "old run", old);
  CHECK(old.squash_eps == 0);
}

TEST_CASE("config: --log-std-max and --tsallis-estimator reach the agent, bad ones are refused") {
  CHECK(agent_config(parse({"--log-std-max", "0"}), 17, 6).log_std_max == 0);
  CHECK(agent_config(parse({}), 17, 6).log_std_max == 2);
  CHECK(error_of({"--log-std-max", "3"}) == "--log-std-max: must be in (-5, 2]");
  CHECK(error_of({"--log-std-max", "-5"}) == "--log-std-max: must be in (-5, 2]");
  const std::vector<std::string> tsallis = {"--algo", "mdpo", "--bregman", "tsallis"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), tsallis.begin(), tsallis.end());
    return more;
  };
  CHECK(agent_config(parse(with({"--tsallis-estimator", "exact"})), 17, 6).tsallis_estimator ==
        TsallisEstimator::kExact);
  CHECK(agent_config(parse(with({})), 17, 6).tsallis_estimator == TsallisEstimator::kSample);
  const std::string need =
      "--tsallis-estimator exact: needs --bregman tsallis --tsallis-q 2 and "
      "--squash-eps 0 (MDPO's l_2 is linear in the density only there)";
  CHECK(error_of(with({"--tsallis-estimator", "exact", "--tsallis-q", "1.5"})) == need);
  CHECK(error_of(with({"--tsallis-estimator", "exact", "--squash-eps", "1e-6"})) == need);
  CHECK(error_of({"--algo", "mdpo", "--tsallis-estimator", "exact"}) == need);
  TrainConfig back, old;  // config.json keeps both; an older run's has neither
  apply_config_json(
      config_json(parse(with({"--tsallis-estimator", "exact", "--log-std-max", "0"}))), "run",
      back);
  CHECK(back.tsallis_estimator == TsallisEstimator::kExact);
  CHECK(back.log_std_max == 0);
  apply_config_json(R"({"settings": {"algo": "mdpo"}})", "old run", old);
  CHECK(old.tsallis_estimator == TsallisEstimator::kSample);
  CHECK(old.log_std_max == 2);
}

TEST_CASE("config: --log-std-min reaches the agent and config.json, bad ones are refused") {
  CHECK(agent_config(parse({"--log-std-min", "-5"}), 17, 6).log_std_min == -5);
  CHECK(agent_config(parse({}), 17, 6).log_std_min == -20);  // SB3's, every earlier run's
  const std::string range = "--log-std-min: must be in [-20, --log-std-max)";
  CHECK(error_of({"--log-std-min", "-21"}) == range);
  CHECK(error_of({"--log-std-min", "0", "--log-std-max", "0"}) == range);
  CHECK(error_of({"--log-std-min", "2"}) == range);  // the default top
  CHECK(error_of({"--log-std-min", "-6", "--log-std-bound", "tanh"}) ==
        "--log-std-min: sets the clamp's floor; --log-std-bound tanh's range starts at -5 "
        "(give -5 or leave it out)");
  // tanh's own floor composes (the MDPO-Tsallis preset with --log-std-bound tanh)
  CHECK(
      agent_config(parse({"--log-std-min", "-5", "--log-std-bound", "tanh"}), 17, 6).log_std_min ==
      -5);
  TrainConfig back, old;
  apply_config_json(config_json(parse({"--log-std-min", "-5"})), "run", back);
  CHECK(back.log_std_min == -5);
  apply_config_json(R"({"settings": {"algo": "mdpo"}})", "old run", old);
  CHECK(old.log_std_min == -20);
}

TEST_CASE("config: every bad flag or value is one clear line") {
  CHECK(error_of({"--gama", "0.9"}) == "unknown flag --gama (see mdpo train --help)");
  CHECK(error_of({"--gamma", "abc"}) == "--gamma: expected a finite number, got 'abc'");
  CHECK(error_of({"--gamma", "1.5"}) == "--gamma: must be in (0, 1]");
  CHECK(error_of({"--batch-size", "12x"}) == "--batch-size: expected an integer, got '12x'");
  CHECK(error_of({"--batch-size", "0"}) == "--batch-size: must be positive");
  CHECK(error_of({"--algo", "ppo"}) == "--algo: expected one of sac, mdpo, mdpo-auto, got 'ppo'");
  CHECK(error_of({"--seed"}) == "--seed: missing value");
  CHECK(error_of({"--seed", "-1"}) == "--seed: expected a non-negative integer, got '-1'");
  CHECK(error_of({"train"}) == "unexpected argument 'train' (flags start with --)");
  CHECK(error_of({"--algo", "mdpo", "--lambda", "auto"}) ==
        "--lambda: mdpo keeps lambda fixed: give a number (mdpo-auto learns it)");
  CHECK(error_of({"--lambda", "0.3"}) ==
        "--lambda: mdpo-auto learns lambda: give auto or auto:<init>");
  CHECK(error_of({"--lambda", "auto:-1"}) ==
        "--lambda: expected auto:<positive number>, got 'auto:-1'");
  CHECK(error_of({"--tsallis-q", "3"}) == "--tsallis-q: must be in [1, 2]");
  CHECK(error_of({"--hidden", "256,,x"}) == "--hidden: expected an integer, got ''");
  CHECK(error_of({"--threads", "0"}) == "--threads: must be in [1, 1024]");
  CHECK(error_of({"--resume=maybe"}) == "--resume: expected one of true, false, got 'maybe'");
  CHECK(error_of({"--precision", "fp16"}) ==
        "--precision: expected one of fp32, bf16, bf16-backward, got 'fp16'");
  // config.json could not hold these (found by tests/fuzz/fuzz_flags).
  CHECK(error_of({"--env", "Hoppe\xd2-v4"}) == "--env: not valid UTF-8");
  CHECK(error_of({"--run-dir", "runs/\xc0\xaf"}) == "--run-dir: not valid UTF-8");      // overlong
  CHECK(error_of({"--run-dir", "runs/\xed\xa0\x80"}) == "--run-dir: not valid UTF-8");  // surrogate
  CHECK(error_of({"--run-dir", "runs/\xe2\x82"}) == "--run-dir: not valid UTF-8");      // cut short
  CHECK(error_of({"--run-dir", "runs/caf\xc3\xa9-\xf0\x9f\x90\x8d", "--gamma", "2"}) ==
        "--gamma: must be in (0, 1]");  // valid UTF-8 passes
}

TEST_CASE("config: a JSON file of the same keys, flags override it, bad files are one line") {
  const std::string good =
      write_temp("good.json", R"({"algo": "sac", "gamma": 0.95, "seed": 7, "resume": false})");
  TrainConfig c = parse({"--config", good, "--seed", "8"});
  CHECK(c.algo == Algo::kSac);
  CHECK(c.gamma == 0.95);
  CHECK(c.seed == 8);
  const std::string unknown = write_temp("unknown.json", R"({"gamma": 0.9, "learning_rate": 1})");
  CHECK(error_of({"--config", unknown}) == "--config " + unknown + ": unknown key 'learning_rate'");
  const std::string broken = write_temp("broken.json", "{\"gamma\": ");
  CHECK(error_of({"--config", broken}).rfind("--config " + broken + ": not valid JSON", 0) == 0);
  const std::string bad_value = write_temp("bad_value.json", R"({"gamma": "x"})");
  CHECK(error_of({"--config", bad_value}) ==
        "--config " + bad_value + ": --gamma: expected a finite number, got 'x'");
  CHECK(error_of({"--config", "/nonexistent.json"}) ==
        "--config /nonexistent.json: cannot open the file");
}

TEST_CASE("config: config.json round-trips through --config, and --help lists every flag") {
  TrainConfig c = parse({"--algo", "mdpo", "--lambda", "0.3", "--hidden", "64,64", "--seed", "5"});
  const std::string path = write_temp("run_config.json", config_json(c));
  TrainConfig back = parse({"--config", path});
  CHECK(config_json(back) == config_json(c));
  // Text settings stay text, even when they read as numbers (tests/fuzz/fuzz_flags found a
  // --run-dir or --env of digits that config.json's writer took for an int64 and overflowed).
  for (const char* dir : {"1e5", "007", "-444444444444444444442"}) {
    TrainConfig n = parse({"--run-dir", dir});
    TrainConfig n_back = parse({"--config", write_temp("text.json", config_json(n))});
    CHECK(n_back.run_dir == dir);
  }
  const std::string help = train_help();
  for (const char* flag : {"--algo",
                           "--env",
                           "--seed",
                           "--total-timesteps",
                           "--learning-starts",
                           "--buffer-size",
                           "--batch-size",
                           "--gamma",
                           "--tau",
                           "--policy-lr",
                           "--q-lr",
                           "--alpha",
                           "--lambda",
                           "--bregman",
                           "--tsallis-q",
                           "--bregman-step",
                           "--old-policy-interval",
                           "--preset",
                           "--threads",
                           "--run-dir",
                           "--eval-freq",
                           "--eval-episodes",
                           "--checkpoint-freq",
                           "--resume",
                           "--config"}) {
    CHECK_MESSAGE(help.find(flag) != std::string::npos, flag);
  }
  CHECK(help.find("(default: 0.99)") != std::string::npos);
  CHECK(help.find("(default: -20)") != std::string::npos);  // a whole number as one, not -2e+01
  CHECK(help.find("e+0") == std::string::npos);
}

TEST_CASE("config: warnings for runs that learn nothing or can diverge") {
  auto warned = [](std::vector<std::string> args, const std::string& part) {
    const std::vector<std::string> w = warnings(parse(std::move(args)));
    return std::any_of(w.begin(), w.end(),
                       [&](const std::string& x) { return x.find(part) != std::string::npos; });
  };
  CHECK(warnings(parse({})).empty());  // the defaults
  CHECK(warned({"--lambda", "auto:1.0"}, "--lambda 1 is above --bregman-step 0.4"));
  CHECK(warned({"--algo", "mdpo", "--lambda", "0.5"}, "is above --bregman-step"));
  CHECK_FALSE(warned({"--lambda", "auto:1.0", "--old-policy-interval", "1"}, "bregman-step"));
  // With c_k = max(c, lambda) the old-policy term's weight is never positive.
  CHECK_FALSE(
      warned({"--lambda", "auto:1.0", "--bregman-step-at-least-lambda", "true"}, "bregman-step"));
  CHECK(warnings(parse({"--preset", "mdpo-auto-released"})).empty());  // m = 1: theta_k = theta
  CHECK(warned({"--total-timesteps", "100"}, "makes no gradient step"));
}

}  // namespace
}  // namespace mdpo::rl
