// End to end: SAC, MDPO and MDPO-Auto learn InvertedPendulum-v4 over several seeds.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "rl/trainer.hpp"
#include "tests/rl/train_helpers.hpp"

namespace mdpo::rl {
namespace {

namespace fs = std::filesystem;

// The step of the first evaluation (every 2,000 steps, 5 episodes) of an InvertedPendulum-v4 run
// with default networks whose mean return reaches 900, within `budget` steps; -1 if none does.
// The run ends there (--stop-at-return), so a seed that learns early costs less.
std::int64_t steps_to_900(const std::vector<std::string>& algo, std::uint64_t seed,
                          std::int64_t budget) {
  const std::string dir = temp_dir("learn_" + algo[1] + "_" + std::to_string(seed));
  std::vector<std::string> args = {"--env",
                                   "InvertedPendulum-v4",
                                   "--total-timesteps",
                                   std::to_string(budget),
                                   "--learning-starts",
                                   "1000",
                                   "--eval-freq",
                                   "2000",
                                   "--eval-episodes",
                                   "5",
                                   "--buffer-size",
                                   "100000",
                                   "--stop-at-return",
                                   "900",
                                   "--seed",
                                   std::to_string(seed),
                                   "--run-dir",
                                   dir};
  args.insert(args.begin(), algo.begin(), algo.end());
  TrainConfig c = parse_train_args(args);
  finalize(c);
  train(c, quiet);
  std::ifstream in(dir + "/eval.csv");
  std::string line;
  std::getline(in, line);
  std::int64_t reached = -1;
  while (reached < 0 && std::getline(in, line)) {
    std::stringstream s(line);
    std::string step, mean;
    std::getline(s, step, ',');
    std::getline(s, mean, ',');
    if (std::stod(mean) >= 900) reached = std::stoll(step);
  }
  fs::remove_all(dir);
  return reached;
}

// How many of seeds 0-4 reach 900 within the budget (stopping once `enough` have); each seed's
// step goes into the log.
int seeds_reaching_900(const std::vector<std::string>& algo, std::int64_t budget, int enough = 5) {
  int n = 0;
  for (std::uint64_t seed = 0; seed < 5 && n < enough; ++seed) {
    const std::int64_t step = steps_to_900(algo, seed, budget);
    const std::string what = step < 0 ? "not reached" : "900 at step " + std::to_string(step);
    MESSAGE(algo[1] << " seed " << seed << ": " << what);
    n += step > 0;
  }
  return n;
}

// Budgets from runs of these very tests and examples/sweeps/pendulum.json (seeds 0-4, default
// networks; issue 14's note), about 1.3x the slowest seed: SAC reached 900 at 12k-14k steps on
// every seed, MDPO with a fixed lambda at 14k-20k (seed 3 at 20k).
TEST_CASE("learning: SAC reaches 900 on InvertedPendulum-v4 within 20,000 steps on 5 of 5 seeds") {
  CHECK(seeds_reaching_900({"--algo", "sac"}, 20000) == 5);
}

TEST_CASE(
    "learning: MDPO (KL, lambda 0.2) reaches 900 on InvertedPendulum-v4 within 26,000 steps on 5 "
    "of 5 seeds") {
  CHECK(seeds_reaching_900({"--algo", "mdpo", "--lambda", "0.2"}, 26000) == 5);
}

// MDPO-Auto needs more steps than SAC here, and not every seed gets there (issue 14's note: its
// lambda decays from 0.2 to ~0.003 by 20k steps while the trust region holds the entropy up;
// within 20k steps only seed 0 reached 900, seeds 0 and 1 within 24k). What is asserted is what
// was measured, with the budget above it: at least 2 of 5 seeds within 30,000 steps.
TEST_CASE(
    "learning: MDPO-Auto reaches 900 on InvertedPendulum-v4 within 30,000 steps on at least 2 of 5 "
    "seeds") {
  CHECK(seeds_reaching_900({"--algo", "mdpo-auto"}, 30000, 2) >= 2);
}

}  // namespace
}  // namespace mdpo::rl
