// End to end: a run stopped and resumed, refused resumes, and a run that diverges.
#include <doctest/doctest.h>

#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "nn/archive.hpp"
#include "rl/trainer.hpp"
#include "tests/rl/train_helpers.hpp"

namespace mdpo::rl {
namespace {

namespace fs = std::filesystem;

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
    check_same_csvs(whole, parts);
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
  check_same_csvs(whole, parts);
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

}  // namespace
}  // namespace mdpo::rl
