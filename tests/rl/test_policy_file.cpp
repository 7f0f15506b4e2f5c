// Policy files: what a run's policy.bin says about its policy (meta.mean_bound, log_std_max,
// log_std_min), and save_policy_file, the policy alone out of a run (the Python module's
// agent.save).
#include <doctest/doctest.h>

#include <filesystem>

#include "nn/archive.hpp"
#include "rl/evaluate.hpp"
#include "rl/trainer.hpp"
#include "tests/rl/train_helpers.hpp"

namespace mdpo::rl {
namespace {

namespace fs = std::filesystem;

// A copy of archive a with the meta entry `key` set to `value` (added if a lacks it).
nn::TensorArchive with_meta(const nn::TensorArchive& a, const std::string& key,
                            const std::string& value) {
  nn::TensorArchive out;
  for (const std::string& name : a.names()) {
    if (name == "meta.obs_dim" || name == "meta.act_dim") {
      out.put_int(name, a.get_int(name));
    } else if (name.rfind("meta.", 0) == 0) {
      out.put_string(name, name == key ? value : a.get_string(name));
    } else {
      const auto [r, c] = a.shape(name);
      Matrix<float> m(r, c);
      a.get(name, m);
      out.put(name, m);
    }
  }
  if (!a.contains(key)) out.put_string(key, value);
  return out;
}

TEST_CASE("policy file: a --mean-bound or --log-std-max run's policy.bin carries it, only then") {
  const std::string bound = temp_dir("pf_bound"), plain = temp_dir("pf_plain");
  train(small("sac", bound, 400, {"--mean-bound", "9", "--log-std-max", "0"}), quiet);
  train(small("sac", plain, 400), quiet);
  CHECK(load_saved_policy(bound).policy.config().mean_bound == 9);
  CHECK(load_saved_policy(bound).policy.config().log_std_max == 0);
  CHECK(load_saved_policy(plain).policy.config().log_std_max == 2);
  CHECK_FALSE(nn::TensorArchive::load(plain + "/policy.bin").contains("meta.log_std_max"));
  CHECK(load_saved_policy(bound + "/checkpoint.bin").policy.config().mean_bound == 9);
  CHECK(load_saved_policy(plain).policy.config().mean_bound == 0);
  CHECK_FALSE(nn::TensorArchive::load(plain + "/policy.bin").contains("meta.mean_bound"));
  with_meta(nn::TensorArchive::load(bound + "/policy.bin"), "meta.mean_bound", "-1")
      .save(bound + "/bad.bin");
  CHECK_THROWS_WITH_AS(load_saved_policy(bound + "/bad.bin"), "policy: bad meta.mean_bound '-1'",
                       nn::FormatError);
  fs::remove_all(bound);
  fs::remove_all(plain);
}

TEST_CASE("policy file: a --log-std-min run's policy.bin carries it, one out of range is refused") {
  const std::string floor = temp_dir("pf_floor"), plain = temp_dir("pf_floor_plain");
  train(small("mdpo", floor, 400, {"--log-std-min", "-5", "--log-std-max", "0"}), quiet);
  train(small("mdpo", plain, 400), quiet);
  CHECK(load_saved_policy(floor).policy.config().log_std_min == -5);
  CHECK(load_saved_policy(floor + "/checkpoint.bin").policy.config().log_std_min == -5);
  CHECK(load_saved_policy(plain).policy.config().log_std_min == -20);
  CHECK_FALSE(nn::TensorArchive::load(plain + "/policy.bin").contains("meta.log_std_min"));
  const nn::TensorArchive a = nn::TensorArchive::load(floor + "/policy.bin");
  with_meta(a, "meta.log_std_min", "-30").save(floor + "/low.bin");
  CHECK_THROWS_WITH_AS(load_saved_policy(floor + "/low.bin"), "policy: bad meta.log_std_min '-30'",
                       nn::FormatError);
  with_meta(a, "meta.log_std_min", "0.5").save(floor + "/above.bin");  // above log_std_max 0
  CHECK_THROWS_WITH_AS(load_saved_policy(floor + "/above.bin"),
                       "policy: meta.log_std_min 0.5 does not fit its range (log_std_max 0, clamp)",
                       nn::FormatError);
  with_meta(with_meta(a, "meta.log_std_bound", "tanh"), "meta.log_std_min", "-6")
      .save(floor + "/tanh.bin");
  CHECK_THROWS_AS(load_saved_policy(floor + "/tanh.bin"), nn::FormatError);
  fs::remove_all(floor);
  fs::remove_all(plain);
}

TEST_CASE("policy file: save_policy_file writes the policy alone, which evaluates the same") {
  const std::string dir = temp_dir("pf_save");
  train(small("mdpo-auto", dir, 600, {"--pause-at", "500"}), quiet);  // a checkpoint, no policy
  REQUIRE_FALSE(fs::exists(dir + "/policy.bin"));
  save_policy_file(dir, dir + "/alone.bin");
  CHECK(evaluate_saved_policy(dir + "/alone.bin", 2, 5) == evaluate_saved_policy(dir, 2, 5));
  CHECK(fs::file_size(dir + "/alone.bin") * 10 < fs::file_size(dir + "/checkpoint.bin"));
  CHECK_THROWS_AS(save_policy_file(dir + "/missing", dir + "/x.bin"), std::exception);
  CHECK_FALSE(fs::exists(dir + "/x.bin"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mdpo::rl
