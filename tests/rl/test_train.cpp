// End to end: determinism of whole runs, the diagnostics and files a run writes, every task.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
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

}  // namespace
}  // namespace mdpo::rl
