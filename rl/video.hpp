// Videos of a policy: deterministic evaluation episodes rendered offscreen
// (mujoco_env/render.hpp) and encoded by ffmpeg (mujoco_env/video.hpp), for `mdpo eval --video`
// and `mdpo train --capture-video`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rl/evaluate.hpp"

namespace mdpo::rl {

struct VideoOptions {
  std::vector<std::string> files;  // .mp4 and .gif, each given the same frames
  int width = 480, height = 480;
  std::string camera;           // "": the task's default
  int episodes = 0;             // episodes recorded, from the first; 0: all
  std::int64_t max_frames = 0;  // frames per file at most; 0: no limit
};

// Evaluates exactly as evaluate_policy does (the same returns: rendering only reads the state)
// and records the episodes into every file, at Gym's frame rate (1/dt, rounded), with the
// episode's return and step drawn in the corner. A file appears only once it is complete.
std::vector<double> evaluate_with_video(TanhGaussianPolicy<float>& policy, env::Env& env,
                                        int episodes, std::uint64_t seed,
                                        const VideoOptions& video);

}  // namespace mdpo::rl
