// Policy files: what a run's policy.bin says about its policy (meta.mean_bound, log_std_max), and
// save_policy_file, the policy alone out of a run (the Python module's agent.save).
#include <doctest/doctest.h>

#include <filesystem>

#include "nn/archive.hpp"
#include "rl/evaluate.hpp"
#include "rl/trainer.hpp"
#include "tests/rl/train_helpers.hpp"

namespace mdpo::rl {
namespace {

namespace fs = std::filesystem;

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
  nn::TensorArchive a = nn::TensorArchive::load(bound + "/policy.bin");
  nn::TensorArchive bad;
  for (const std::string& name : a.names()) {
    if (name == "meta.mean_bound") {
      bad.put_string(name, "-1");
    } else if (name.rfind("meta.", 0) == 0 && name != "meta.obs_dim" && name != "meta.act_dim") {
      bad.put_string(name, a.get_string(name));
    } else if (name == "meta.obs_dim" || name == "meta.act_dim") {
      bad.put_int(name, a.get_int(name));
    } else {
      const auto [r, c] = a.shape(name);
      Matrix<float> m(r, c);
      a.get(name, m);
      bad.put(name, m);
    }
  }
  bad.save(bound + "/bad.bin");
  CHECK_THROWS_WITH_AS(load_saved_policy(bound + "/bad.bin"), "policy: bad meta.mean_bound '-1'",
                       nn::FormatError);
  fs::remove_all(bound);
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
