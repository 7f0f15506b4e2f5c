#include "rl/video.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

#include "mujoco_env/render.hpp"
#include "mujoco_env/video.hpp"

namespace mdpo::rl {

std::vector<double> evaluate_with_video(TanhGaussianPolicy<float>& policy, env::Env& e,
                                        int episodes, std::uint64_t seed,
                                        const VideoOptions& video) {
  for (const std::string& f : video.files) env::video_format(f);  // a bad name fails first
  env::Renderer renderer(e, video.width, video.height, video.camera);
  const double fps = std::round(1.0 / e.dt());  // Gym's metadata["render_fps"]
  std::vector<std::unique_ptr<env::VideoWriter>> writers;
  for (const std::string& f : video.files) {
    writers.push_back(std::make_unique<env::VideoWriter>(f, video.width, video.height, fps));
  }
  std::int64_t frames = 0;
  auto record = [&](int episode, int step, double ret) {
    if (video.episodes > 0 && episode >= video.episodes) return;
    if (video.max_frames > 0 && frames >= video.max_frames) return;
    char values[96];
    std::snprintf(values, sizeof values, "%d\n%d\n%.1f", episode + 1, step, ret);
    const env::Frame& frame = renderer.render("episode\nstep\nreturn", values);
    for (auto& w : writers) w->add(frame);
    ++frames;
  };
  std::vector<double> returns = evaluate_policy(policy, e, episodes, seed, record);
  for (auto& w : writers) w->close();
  return returns;
}

}  // namespace mdpo::rl
