// End to end: determinism of whole runs, exact resume, and that SAC and MDPO-Auto learn.
#include <doctest/doctest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "autodiff/gemm.hpp"
#include "mujoco_env/env.hpp"
#include "nn/archive.hpp"
#include "rl/trainer.hpp"
#include "tests/rl/train_helpers.hpp"

namespace mdpo::rl {
namespace {

namespace fs = std::filesystem;

TEST_CASE("train: two runs with the same seed write identical CSVs (wall clock aside)") {
  for (const char* algo : {"sac", "mdpo", "mdpo-auto"}) {
    INFO(algo);
    const std::string a = temp_dir(std::string(algo) + "_a"),
                      b = temp_dir(std::string(algo) + "_b");
    train(small(algo, a, 1200), quiet);
    train(small(algo, b, 1200), quiet);
    const std::string pa = csv_without(a + "/progress.csv", 2);
    CHECK(pa.size() > 300);
    CHECK(pa == csv_without(b + "/progress.csv", 2));
    CHECK(csv_without(a + "/eval.csv", 0) == csv_without(b + "/eval.csv", 0));
    CHECK(fs::exists(a + "/policy.bin"));
    CHECK(fs::exists(a + "/config.json"));
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

TEST_CASE("train: progress.csv's diagnostics say how the window's updates went") {
  for (const char* algo : {"sac", "mdpo"}) {
    CAPTURE(algo);
    const std::string dir = temp_dir(std::string("diagnostics_") + algo);
    train(small(algo, dir, 1200), quiet);
    std::ifstream in(dir + "/progress.csv");
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    std::stringstream hs(line);
    for (std::string cell; std::getline(hs, cell, ',');) header.push_back(cell);
    auto col = [&](const std::string& name) {
      const auto it = std::find(header.begin(), header.end(), name);
      REQUIRE(it != header.end());
      return static_cast<std::size_t>(it - header.begin());
    };
    REQUIRE(header.back() == "time_s");  // the wall-clock columns stay last
    int rows = 0;
    while (std::getline(in, line)) {
      std::vector<std::string> v;
      std::stringstream ls(line);
      for (std::string cell; std::getline(ls, cell, ',');) v.push_back(cell);
      REQUIRE(v.size() == header.size());
      if (v[col("updates")].empty() || v[col("updates")] == "0") {
        CHECK(v[col("q_abs_max")].empty());  // no update, nothing to report
        continue;
      }
      auto x = [&](const char* name) { return std::stod(v[col(name)]); };
      ++rows;
      CHECK(x("q_abs_mean") > 0);
      CHECK(x("q_abs_mean") <= x("q_abs_max"));
      CHECK(x("target_abs_max") > 0);
      CHECK(x("log_std_min") >= -20);
      CHECK(x("log_std_min") <= x("log_std_max"));
      CHECK(x("log_std_max") <= 2);
      CHECK(x("log_term_abs_max") > 0);
      CHECK(x("actor_grad_norm") > 0);
      CHECK(x("critic_grad_norm") > 0);
      CHECK(x("critic_loss_max") >= x("critic_loss") * (1 - 1e-6));  // the max bounds the mean
      CHECK(x("mu_abs_max") > 0);
    }
    CHECK(rows >= 4);
    fs::remove_all(dir);
  }
}

TEST_CASE("train: progress.csv's mu_abs_max is the mean the policy acts with, under --mean-bound") {
  const std::string dir = temp_dir("mu_bound");
  train(small("mdpo", dir, 1200, {"--mean-bound", "0.05"}), quiet);
  std::ifstream in(dir + "/progress.csv");
  std::string line;
  std::getline(in, line);
  const std::size_t at = static_cast<std::size_t>(
      std::count(line.begin(), line.begin() + static_cast<long>(line.find(",mu_abs_max,")), ',') +
      1);
  int bound = 0, rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> v;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) v.push_back(cell);
    if (v.at(at).empty()) continue;  // before the first update
    ++rows;
    const float mu = static_cast<float>(std::stod(v[at]));  // the float policy's own value
    CHECK(mu <= 0.05f);
    bound += mu == 0.05f;
  }
  CHECK(rows >= 4);
  CHECK(bound == rows);  // an untrained mean passes 0.05 somewhere in every window
  fs::remove_all(dir);
}

TEST_CASE("train: --probe-steps writes one row per sample of those updates and changes nothing") {
  for (const char* algo : {"sac", "mdpo"}) {
    CAPTURE(algo);
    const std::string plain = temp_dir(std::string("probe_plain_") + algo),
                      probed = temp_dir(std::string("probe_") + algo);
    train(small(algo, plain, 900), quiet);
    train(small(algo, probed, 900, {"--probe-steps", "400:402"}), quiet);
    CHECK(csv_without(plain + "/progress.csv", 2) == csv_without(probed + "/progress.csv", 2));
    CHECK(csv_without(plain + "/eval.csv", 0) == csv_without(probed + "/eval.csv", 0));
    std::ifstream in(probed + "/probe.csv");
    std::string line;
    std::getline(in, line);
    CHECK(line + "\n" == probe_header());
    int rows = 0;
    while (std::getline(in, line)) {
      ++rows;
      CHECK(line.rfind(std::to_string(400 + (rows - 1) / 64) + ",", 0) == 0);  // batch 64
    }
    CHECK(rows == 3 * 64);
    fs::remove_all(plain);
    fs::remove_all(probed);
  }
}

TEST_CASE("train: --keep-checkpoints N keeps the last N checkpoints beside checkpoint.bin") {
  const std::string dir = temp_dir("keep");
  train(small("sac", dir, 1500, {"--checkpoint-freq", "300", "--keep-checkpoints", "2"}), quiet);
  std::vector<std::string> kept;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("checkpoint-", 0) == 0) kept.push_back(name);
  }
  std::sort(kept.begin(), kept.end());
  CHECK(kept == std::vector<std::string>{"checkpoint-1200.bin", "checkpoint-1500.bin"});
  // Each is the whole checkpoint of its own step.
  const std::string again = temp_dir("keep_again");
  fs::copy(dir, again);
  fs::rename(again + "/checkpoint-1200.bin", again + "/checkpoint.bin");
  nn::TensorArchive a = nn::TensorArchive::load(again + "/checkpoint.bin");
  CHECK(a.get_int("counters.step") == 1200);
  fs::remove_all(dir);
  fs::remove_all(again);
}

TEST_CASE("train: mdpo train runs and evaluates on every task") {
  std::vector<std::string> ids = env::env_ids();
  ids.push_back("Ant-v4:use_contact_forces=true");
  for (const std::string& id : ids) {
    INFO(id);
    const std::string d = temp_dir("task");
    TrainConfig c = small("mdpo-auto", d, 500);
    c.env = id;
    c.eval_episodes = 1;
    train(c, quiet);
    std::ifstream eval(d + "/eval.csv");
    std::string header, row;
    std::getline(eval, header);
    CHECK(std::getline(eval, row));  // the evaluation at step 400
    CHECK(row.rfind("400,", 0) == 0);
    CHECK(fs::exists(d + "/policy.bin"));
    fs::remove_all(d);
  }
}

TEST_CASE("train: on 2 threads too, two runs with the same seed write identical CSVs") {
  const std::string a = temp_dir("threads_a"), b = temp_dir("threads_b");
  for (const std::string& dir : {a, b}) {
    TrainConfig c = small("sac", dir, 800);
    c.hidden = {128, 128};  // large enough products for Eigen to split them
    c.threads = 2;
    train(c, quiet);
  }
  CHECK(csv_without(a + "/progress.csv", 2) == csv_without(b + "/progress.csv", 2));
  CHECK(csv_without(a + "/eval.csv", 0) == csv_without(b + "/eval.csv", 0));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("train: --precision bf16 and bf16-backward runs are deterministic, and differ") {
  std::string why;
  if (!ad::bf16_supported(&why)) {
    TrainConfig c = small("sac", temp_dir("bf16_refused"), 800);
    c.precision = ad::Precision::bf16;
    CHECK_THROWS_WITH_AS(finalize(c), why.c_str(), UsageError);
    MESSAGE("bf16 runs not checked here: " << why);
    return;
  }
  for (int threads : {1, 2}) {
    INFO(threads, " threads");
    std::vector<std::string> progress;  // fp32, bf16, bf16-backward
    for (ad::Precision p :
         {ad::Precision::fp32, ad::Precision::bf16, ad::Precision::bf16_backward}) {
      INFO("precision ", static_cast<int>(p));
      const std::string a = temp_dir("bf16_a"), b = temp_dir("bf16_b");
      for (const std::string& dir : {a, b}) {
        TrainConfig c = small("mdpo-auto", dir, 800);
        c.threads = threads;
        c.precision = p;
        train(c, quiet);
      }
      progress.push_back(csv_without(a + "/progress.csv", 2));
      CHECK(progress.back() == csv_without(b + "/progress.csv", 2));
      CHECK(csv_without(a + "/eval.csv", 0) == csv_without(b + "/eval.csv", 0));
      for (const std::string& dir : {a, b}) fs::remove_all(dir);
    }
    // The bf16 products did run, and bf16-backward's forward is not bf16's.
    CHECK(progress[1] != progress[0]);
    CHECK(progress[2] != progress[0]);
    CHECK(progress[2] != progress[1]);
  }
}

TEST_CASE("train: the released preset's settings spelled out as flags make the same run") {
  // clang-format off
  const std::vector<std::string> spelled = {
      "--lambda", "auto:1", "--old-policy-interval", "1", "--bregman-step", "0.4",
      "--log-type", "log", "--old-term-scale", "2", "--timeout-terminal", "true", "--exploration"};
  // clang-format on
  std::vector<std::string> progress;  // preset, spelled out, spelled out but stochastic
  for (const char* exploration : {"", "deterministic", "stochastic"}) {
    INFO(exploration);
    const std::string d = temp_dir("preset");
    std::vector<std::string> extra = {"--preset", "mdpo-auto-released"};
    if (*exploration) {
      extra = spelled;
      extra.push_back(exploration);
    }
    train(small("mdpo-auto", d, 1200, extra), quiet);
    progress.push_back(csv_without(d + "/progress.csv", 2) + csv_without(d + "/eval.csv", 0));
    fs::remove_all(d);
  }
  CHECK(progress[0].size() > 300);
  CHECK(progress[1] == progress[0]);
  CHECK(progress[2] != progress[0]);
}

TEST_CASE("train: --stop-at-return ends the run, finished, at the first evaluation reaching it") {
  for (const double threshold : {-1e9, 1e9}) {  // reached at once; never reached
    INFO(threshold);
    const std::string d = temp_dir("stop_at_return");
    TrainConfig c = small("sac", d, 1200);
    c.stop_at_return = threshold;
    const TrainResult r = train(c, quiet);
    const bool reached = threshold < 0;
    CHECK(r.step == (reached ? 400 : 1200));  // evaluations every 400 steps
    std::ifstream eval(d + "/eval.csv");
    const std::string csv((std::istreambuf_iterator<char>(eval)), {});
    CHECK(std::count(csv.begin(), csv.end(), '\n') == (reached ? 2 : 4));  // header + rows
    CHECK(fs::exists(d + "/policy.bin"));
    fs::remove_all(d);
  }
}

TEST_CASE("train: a run stopped after a checkpoint and resumed writes the same CSVs") {
  for (const char* algo : {"sac", "mdpo-auto"}) {
    INFO(algo);
    const std::string whole = temp_dir(std::string(algo) + "_whole"),
                      parts = temp_dir(std::string(algo) + "_parts");
    train(small(algo, whole, 1500), quiet);
    train(small(algo, parts, 900), quiet);  // ends with a checkpoint at step 900
    // Rows after the checkpoint would be cut back on resume: simulate a run that wrote some.
    std::ofstream(parts + "/progress.csv", std::ios::app)
        << "garbage written after the checkpoint\n";
    TrainConfig resumed = small(algo, parts, 1500);
    resumed.resume = true;
    train(resumed, quiet);
    CHECK(csv_without(whole + "/progress.csv", 2) == csv_without(parts + "/progress.csv", 2));
    CHECK(csv_without(whole + "/eval.csv", 0) == csv_without(parts + "/eval.csv", 0));
    fs::remove_all(whole);
    fs::remove_all(parts);
  }
}

TEST_CASE(
    "train: a run paused at --pause-at and resumed writes the same CSVs as one never paused") {
  const std::string whole = temp_dir("pause_whole"), parts = temp_dir("pause_parts");
  train(small("mdpo-auto", whole, 1500), quiet);
  TrainConfig first = small("mdpo-auto", parts, 1500);
  first.pause_at = 1100;  // not a checkpoint step (700): the pause writes one of its own
  const TrainResult r = train(first, quiet);
  CHECK(r.paused);
  CHECK_FALSE(r.interrupted);
  CHECK(r.step == 1100);
  CHECK_FALSE(fs::exists(parts + "/policy.bin"));
  std::ifstream config(parts + "/config.json");
  const std::string saved((std::istreambuf_iterator<char>(config)), {});
  CHECK(saved.find("pause-at") == std::string::npos);  // a resume goes on to the end
  std::ofstream(parts + "/checkpoint.bin.tmp.99999") << "left by a kill inside a write";
  TrainConfig resumed = small("mdpo-auto", parts, 1500);
  resumed.resume = true;
  const TrainResult end = train(resumed, quiet);
  CHECK_FALSE(end.paused);
  CHECK(end.step == 1500);
  CHECK(fs::exists(parts + "/policy.bin"));
  CHECK_FALSE(fs::exists(parts + "/checkpoint.bin.tmp.99999"));
  CHECK(csv_without(whole + "/progress.csv", 2) == csv_without(parts + "/progress.csv", 2));
  CHECK(csv_without(whole + "/eval.csv", 0) == csv_without(parts + "/eval.csv", 0));
  fs::remove_all(whole);
  fs::remove_all(parts);
}

TEST_CASE(
    "train: refuses to overwrite a run, resumes only from a checkpoint, evaluates a saved policy") {
  const std::string dir = temp_dir("guard");
  train(small("sac", dir, 400), quiet);
  CHECK_THROWS_WITH_AS(train(small("sac", dir, 400), quiet),
                       doctest::Contains("holds a run already (continue it with --resume)"),
                       UsageError);
  const std::vector<double> r = evaluate_saved_policy(dir, 3, 1);
  CHECK(r.size() == 3);
  CHECK(r == evaluate_saved_policy(dir + "/policy.bin", 3, 1));
  fs::remove(dir + "/checkpoint.bin");
  TrainConfig c = small("sac", dir, 800);
  c.resume = true;
  // A finished run whose checkpoint is gone is not started again over its policy.
  CHECK_THROWS_WITH_AS(train(c, quiet), doctest::Contains("has no checkpoint.bin"), UsageError);
  fs::remove_all(dir);
  fs::create_directories(dir);
  CHECK_THROWS_WITH_AS(train(c, quiet), doctest::Contains("has no checkpoint.bin"), UsageError);
  fs::remove_all(dir);
}

TEST_CASE("train: a resume that fails to load leaves the run's files as they were") {
  const std::string dir = temp_dir("failed_resume");
  train(small("sac", dir, 900), quiet);
  std::ofstream(dir + "/progress.csv", std::ios::app) << "a row after the checkpoint\n";
  const auto progress = fs::file_size(dir + "/progress.csv");
  const auto eval = fs::file_size(dir + "/eval.csv");
  for (const std::vector<Index>& hidden : {std::vector<Index>{16, 16}, {32, 32, 32}}) {
    TrainConfig c = small("sac", dir, 1500);
    c.hidden = hidden;  // networks of other shapes than the checkpoint's
    c.resume = true;
    CHECK_THROWS(train(c, quiet));
    CHECK(fs::file_size(dir + "/progress.csv") == progress);
    CHECK(fs::file_size(dir + "/eval.csv") == eval);
  }
  TrainConfig other = small("mdpo-auto", dir, 1500);  // another algorithm
  other.resume = true;
  CHECK_THROWS(train(other, quiet));
  CHECK(fs::file_size(dir + "/progress.csv") == progress);
  fs::remove_all(dir);
}

TEST_CASE("train: a checkpoint with a valid checksum but impossible contents is refused") {
  const std::string dir = temp_dir("crafted");
  train(small("sac", dir, 900), quiet);
  const std::string path = dir + "/checkpoint.bin";
  const nn::TensorArchive good = nn::TensorArchive::load(path);
  const auto progress = fs::file_size(dir + "/progress.csv");
  auto refused = [&](const std::function<void(nn::TensorArchive&)>& edit, const char* message) {
    nn::TensorArchive a = good;
    edit(a);
    a.save(path);  // a fresh, valid checksum
    TrainConfig c = small("sac", dir, 1500);
    c.resume = true;
    CHECK_THROWS_WITH(train(c, quiet), doctest::Contains(message));
    CHECK(fs::file_size(dir + "/progress.csv") == progress);
  };
  refused([](nn::TensorArchive& a) { a.put_int("counters.step", INT64_MIN); },
          "counters out of range");
  refused([](nn::TensorArchive& a) { a.put_int("counters.step", 5000); }, "counters out of range");
  refused([](nn::TensorArchive& a) { a.put_int("counters.episodes", -1); },
          "counters out of range");
  refused(
      [](nn::TensorArchive& a) {
        std::string name;  // the first layer weight in the file
        for (const std::string& n : a.names()) {
          if (name.empty() && n.size() > 7 && n.substr(n.size() - 7) == ".weight") name = n;
        }
        REQUIRE(!name.empty());
        const auto [r, c] = a.shape(name);
        Matrix<float> w(r, c);
        a.get(name, w);
        w(0, 0) = NAN;
        a.put(name, w);
      },
      "holds NaN or infinity");
  refused([](nn::TensorArchive& a) { a.put_int("replay.next", 3); }, "replay buffer");
  good.save(path);
  TrainConfig c = small("sac", dir, 1500);
  c.resume = true;
  train(c, quiet);  // the untouched checkpoint still resumes
  fs::remove_all(dir);
}

TEST_CASE("train: a loss that turns NaN or infinite stops the run at once, naming the step") {
  const std::string dir = temp_dir("diverge");
  TrainConfig c = small("sac", dir, 1500);
  c.q_lr = 1e30;  // the critics blow up within a few updates
  CHECK_THROWS_WITH_AS(train(c, quiet),
                       doctest::Contains("; stopped (no checkpoint was written yet)"), Diverged);
  std::ifstream in(dir + "/progress.csv");
  const std::string csv((std::istreambuf_iterator<char>(in)), {});
  CHECK(csv.find(",nan,") == std::string::npos);  // it stopped before writing one
  fs::remove_all(dir);
}

TEST_CASE(
    "train: a diverged run names the first non-finite quantity and keeps its last good "
    "checkpoint") {
  for (const char* algo : {"sac", "mdpo"}) {
    CAPTURE(algo);
    const std::string dir = temp_dir(std::string("diverge_kept_") + algo);
    TrainConfig c = small(algo, dir, 1500, {"--checkpoint-freq", "300"});
    c.q_lr = 1e30;  // the critics blow up in the first updates after step 300
    std::string first;
    try {
      train(c, quiet);
    } catch (const Diverged& e) {
      first = e.what();
    }
    // The critics' first step makes them non-finite. SAC's actor loss, computed after that step
    // from the new critics, shows it first; MDPO computes both losses before its steps, so in
    // its next update the V target, min(Q1, Q2) of the new critics, goes first: before the
    // critic loss that averages it.
    const std::string want = std::string(algo) == "sac"
                                 ? ": the actor loss is "
                                 : ": the critic loss's target (max |y|) is ";
    CHECK_MESSAGE(first.find(want) != std::string::npos, first);
    CHECK(first.find("; stopped (the last checkpoint, at step 300, is intact)") !=
          std::string::npos);
    // That checkpoint is the one before the first update: finite, and it resumes to the same stop.
    c.resume = true;
    CHECK_THROWS_WITH_AS(train(c, quiet), first.c_str(), Diverged);
    fs::remove_all(dir);
  }
}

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
