// The mdpo command: `mdpo train [flags]`, `mdpo eval RUN_DIR|FILE [--episodes K] [--seed S]`.
// Bad input prints one line and exits with status 2; a stopped run exits 130 (SIGINT) or 143.
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "rl/trainer.hpp"
#include "rl/video.hpp"

namespace {

using mdpo::rl::UsageError;

const char* kUsage =
    "usage: mdpo train [--flag value ...]   train an agent (mdpo train --help lists the flags)\n"
    "       mdpo eval RUN_DIR|FILE [--episodes K] [--seed S]\n"
    "                 [--video FILE.mp4] [--gif FILE.gif] [--frame FILE.png] [--width W]\n"
    "                 [--height H] [--camera NAME] [--video-length FRAMES]\n"
    "                                        evaluate a saved policy deterministically; the\n"
    "                                        episodes as a video (480x480, the task's camera),\n"
    "                                        --frame: the last frame as a still\n";

void print_returns(const std::vector<double>& r) {
  double mean = 0, var = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    std::printf("episode %zu: return %.2f\n", i, r[i]);
    mean += r[i];
  }
  mean /= static_cast<double>(r.size());
  for (double x : r) var += (x - mean) * (x - mean);
  std::printf("mean return %.2f +- %.2f (std over %zu episodes)\n", mean,
              std::sqrt(var / static_cast<double>(r.size())), r.size());
}

int train(const std::vector<std::string>& args) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << mdpo::rl::train_help();
      return 0;
    }
  }
  const mdpo::rl::TrainConfig c = mdpo::rl::train_config(args);
  for (const std::string& w : mdpo::rl::warnings(c))
    std::fprintf(stderr, "mdpo: warning: %s\n", w.c_str());
  const mdpo::rl::TrainResult r = mdpo::rl::train(c, std::cerr);
  std::cerr << "\n";
  if (!r.last_eval.empty()) {
    std::printf("last evaluation:\n");
    print_returns(r.last_eval);
  }
  std::printf("outputs in %s (config.json, progress.csv, eval.csv, checkpoint.bin%s)\n",
              r.run_dir.c_str(), r.interrupted || r.paused ? "" : ", policy.bin");
  if (r.paused) std::printf("paused at step %lld\n", static_cast<long long>(r.step));
  return r.interrupted ? 128 + r.signal : 0;  // 130 after SIGINT, 143 after SIGTERM
}

// A non-negative integer flag value within [lo, hi].
unsigned long long eval_int(const std::string& flag, const std::string& s, unsigned long long lo,
                            unsigned long long hi) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (*end || s.empty() || s[0] == '-' || errno)
    throw UsageError(flag + ": expected a non-negative integer, got '" + s + "'");
  if (v < lo || v > hi) {
    throw UsageError(flag + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "]");
  }
  return v;
}

int eval(const std::vector<std::string>& args) {
  if (args.empty() || args[0].rfind("--", 0) == 0)
    throw UsageError("mdpo eval: needs RUN_DIR or a policy file");
  unsigned long long episodes = 10, seed = 12345;
  mdpo::rl::VideoOptions video;
  bool video_flags = false;  // --width and the like, which need --video or --gif
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (i + 1 >= args.size()) throw UsageError(flag + ": missing value");
    const std::string& s = args[++i];
    if (flag == "--episodes") {
      episodes = eval_int(flag, s, 1, 1'000'000);
    } else if (flag == "--seed") {
      seed = eval_int(flag, s, 0, ~0ull);  // any 64-bit value
    } else if (flag == "--video" || flag == "--gif" || flag == "--frame") {
      const std::string ext = flag == "--video" ? ".mp4" : flag == "--gif" ? ".gif" : ".png";
      if (s.size() <= 4 || s.compare(s.size() - 4, 4, ext) != 0) {
        throw UsageError(flag + " " + s + ": expected a " + ext + " file");
      }
      video.files.push_back(s);
    } else if (flag == "--width" || flag == "--height") {
      (flag == "--width" ? video.width : video.height) =
          static_cast<int>(eval_int(flag, s, 16, 4096));
      video_flags = true;
    } else if (flag == "--camera") {
      video.camera = s;
      video_flags = true;
    } else if (flag == "--video-length") {
      video.max_frames = static_cast<std::int64_t>(eval_int(flag, s, 1, 100'000'000));
      video_flags = true;
    } else {
      throw UsageError("mdpo eval: unknown flag " + flag);
    }
  }
  if (video_flags && video.files.empty())
    throw UsageError("--width, --height, --camera, --video-length: need --video, --gif or --frame");
  print_returns(mdpo::rl::evaluate_saved_policy(args[0], static_cast<int>(episodes),
                                                static_cast<std::uint64_t>(seed), &video));
  for (const std::string& f : video.files) std::printf("video: %s\n", f.c_str());
  return 0;
}

// A default build puts mdpo-x86-64-v4 (AVX-512) and mdpo-x86-64-v3 (AVX2) beside this binary
// (cmake/IsaVariants.cmake): run the best one this CPU supports, with the same arguments. No
// variant there (a -march=native build), or MDPO_NO_DISPATCH=1: this binary runs.
void exec_best_variant(char** argv) {
#ifndef MDPO_ISA_VARIANT
  const char* off = std::getenv("MDPO_NO_DISPATCH");
  if (off && *off && std::string(off) != "0") return;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return;
  __builtin_cpu_init();
  // The levels by their defining features (clang 14 knows no "x86-64-v3" here; F16C, MOVBE,
  // LZCNT and XSAVE, also in v3, come with AVX2 + BMI2 + FMA on every CPU that has those).
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi") &&
                  __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("fma");
  const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512vl");
  const std::pair<const char*, bool> levels[] = {{"x86-64-v4", v4}, {"x86-64-v3", v3}};
  for (const auto& [level, runs_here] : levels) {
    const std::string variant = self.string() + "-" + level;
    if (runs_here && ::access(variant.c_str(), X_OK) == 0) {
      ::execv(variant.c_str(), argv);  // returns only if it failed: then this binary runs
      return;
    }
  }
#else
  (void)argv;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  exec_best_variant(argv);
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty()) {
      std::fputs(kUsage, stderr);
      return 2;
    }
    const std::string cmd = args[0];
    args.erase(args.begin());
    if (cmd == "train") return train(args);
    if (cmd == "eval") return eval(args);
    if (cmd == "--help" || cmd == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    throw UsageError("unknown command '" + cmd + "'");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "mdpo: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "mdpo: out of memory: the run needs more than this machine has (check "
                 "--buffer-size, --batch-size, --hidden)\n");
    return 2;
  } catch (const std::invalid_argument& e) {  // an unknown env id, for one
    std::fprintf(stderr, "mdpo: %s\n", e.what());
    return 2;
  } catch (const mdpo::rl::Diverged& e) {  // non-finite numbers: the same again from the checkpoint
    std::fprintf(stderr, "mdpo: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mdpo: %s\n", e.what());
    return 1;
  }
}
