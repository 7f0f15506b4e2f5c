// rl::TrainHooks: a caller's own environments and a progress callback (what the Python module
// builds on), and the caller's signal handlers back however a run ends.
#include <doctest/doctest.h>

#include <csignal>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "mujoco_env/env.hpp"
#include "rl/trainer.hpp"
#include "tests/rl/train_helpers.hpp"

namespace mdpo::rl {
namespace {

namespace fs = std::filesystem;

// A built-in task behind the interface, counting its steps: a stand-in for a caller's env.
class CountingEnv : public env::Env {
 public:
  CountingEnv(const std::string& id, int& steps) : inner_(env::make_env(id)), steps_(steps) {}
  const std::string& id() const override { return inner_->id(); }
  int obs_dim() const override { return inner_->obs_dim(); }
  int act_dim() const override { return inner_->act_dim(); }
  const std::vector<double>& action_low() const override { return inner_->action_low(); }
  const std::vector<double>& action_high() const override { return inner_->action_high(); }
  double dt() const override { return inner_->dt(); }
  int time_limit() const override { return inner_->time_limit(); }
  const std::vector<double>& reset(std::optional<std::uint64_t> seed) override {
    return inner_->reset(seed);
  }
  env::StepResult step(const double* action) override {
    ++steps_;
    return inner_->step(action);
  }
  const std::vector<double>& obs() const override { return inner_->obs(); }
  env::EnvState capture() const override { return inner_->capture(); }
  void restore(const env::EnvState& s) override { inner_->restore(s); }

 private:
  std::unique_ptr<env::Env> inner_;
  int& steps_;
};

TEST_CASE("train hooks: the caller's envs make the same run as the built-in task") {
  const std::string plain = temp_dir("hooks_plain"), own = temp_dir("hooks_own");
  train(small("sac", plain, 1000), quiet);
  int made = 0, steps = 0;
  TrainHooks hooks;
  hooks.make_env = [&] {
    ++made;
    return std::make_unique<CountingEnv>("InvertedPendulum-v4", steps);
  };
  train(small("sac", own, 1000), quiet, hooks);
  CHECK(made == 2);     // the training env and the evaluation env
  CHECK(steps > 1000);  // the run's 1000 and the evaluations' steps, all through the hook
  CHECK(csv_without(plain + "/progress.csv", 2) == csv_without(own + "/progress.csv", 2));
  CHECK(csv_without(plain + "/eval.csv", 0) == csv_without(own + "/eval.csv", 0));
  hooks.make_env = [] { return std::unique_ptr<env::Env>(); };
  CHECK_THROWS_WITH_AS(train(small("sac", temp_dir("hooks_none"), 100), quiet, hooks),
                       "the run's environment factory made no environment", UsageError);
  fs::remove_all(plain);
  fs::remove_all(own);
}

TEST_CASE(
    "train hooks: on_progress sees each row and evaluation, and false stops with a "
    "checkpoint that --resume continues to the same CSVs") {
  const std::string whole = temp_dir("hooks_whole"), parts = temp_dir("hooks_parts");
  train(small("mdpo-auto", whole, 1500), quiet);
  std::vector<std::pair<std::int64_t, bool>> seen;
  TrainHooks hooks;
  hooks.on_progress = [&](const TrainProgress& p) {
    seen.push_back({p.step, p.evaluated});
    if (p.evaluated) CHECK(p.last_eval.size() == 2);
    return p.step < 600;
  };
  const TrainResult r = train(small("mdpo-auto", parts, 1500), quiet, hooks);
  CHECK(r.stopped);
  CHECK(!r.interrupted);
  CHECK(r.step == 600);
  const std::vector<std::pair<std::int64_t, bool>> want = {
      {200, false}, {400, false}, {400, true}, {600, false}};
  CHECK(seen == want);
  CHECK(fs::exists(parts + "/checkpoint.bin"));
  CHECK(!fs::exists(parts + "/policy.bin"));
  TrainConfig resumed = small("mdpo-auto", parts, 1500);
  resumed.resume = true;
  train(resumed, quiet);
  check_same_csvs(whole, parts);
  fs::remove_all(whole);
  fs::remove_all(parts);
}

void mine(int) {}

TEST_CASE(
    "train hooks: the caller's SIGINT and SIGTERM handlers come back after a run that "
    "throws") {
  auto old_int = std::signal(SIGINT, mine);
  auto old_term = std::signal(SIGTERM, mine);
  TrainHooks hooks;
  hooks.on_progress = [](const TrainProgress&) -> bool {
    throw std::runtime_error("from the hook");
  };
  CHECK_THROWS_WITH(train(small("sac", temp_dir("hooks_throw"), 600), quiet, hooks),
                    "from the hook");
  const bool int_back = std::signal(SIGINT, old_int) == &mine;
  const bool term_back = std::signal(SIGTERM, old_term) == &mine;
  CHECK(int_back);
  CHECK(term_back);
}

}  // namespace
}  // namespace mdpo::rl
