#include "mujoco_env/video.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace mdpo::env {

namespace {

bool ends_with(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// ffmpeg on PATH, or "" where there is none.
std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string f = dirs.substr(start, end - start) + "/ffmpeg";
    if (end > start && ::access(f.c_str(), X_OK) == 0) return f;
    start = end + 1;
  }
  return "";
}

std::string last_line(const std::string& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last.empty() ? "no message" : last;
}

}  // namespace

std::string require_ffmpeg() {
  std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty()) {
    throw std::runtime_error(
        "video: ffmpeg not found; install it (scripts/install-deps, Debian package ffmpeg)");
  }
  return ffmpeg;
}

VideoFormat video_format(const std::string& path) {
  if (ends_with(path, ".mp4")) return VideoFormat::kMp4;
  if (ends_with(path, ".gif")) return VideoFormat::kGif;
  if (ends_with(path, ".png")) return VideoFormat::kPng;
  throw std::invalid_argument(path + ": a video file name ends in .mp4 or .gif (a still: .png)");
}

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : path_(path), width_(width), height_(height) {
  const VideoFormat format = video_format(path);
  const std::string ffmpeg = require_ffmpeg();
  temp_ = path + ".tmp." + std::to_string(::getpid());
  log_ = temp_ + ".log";
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", fps);
  std::vector<std::string> args = {ffmpeg,
                                   "-nostdin",
                                   "-y",
                                   "-loglevel",
                                   "error",
                                   "-f",
                                   "rawvideo",
                                   "-pix_fmt",
                                   "rgb24",
                                   "-s",
                                   size,
                                   "-framerate",
                                   std::to_string(fps),
                                   "-i",
                                   "-"};
  if (format == VideoFormat::kMp4) {
    // The rate again on the output: without it ffmpeg 5.1 writes 125 frames/s as 120. yuv420p
    // needs even sizes: an odd one loses its last row or column.
    args.insert(args.end(), {"-r", rate});
    for (const char* a :
         {"-vf", "crop=trunc(iw/2)*2:trunc(ih/2)*2", "-c:v", "libx264", "-preset", "veryfast",
          "-crf", "23", "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4"}) {
      args.emplace_back(a);
    }
  } else if (format == VideoFormat::kPng) {
    args.insert(args.end(),
                {"-update", "1", "-c:v", "png", "-f", "image2"});  // the last frame stays
  } else {
    // Small first: a tracking camera moves the checker floor in every frame, which GIF's
    // compression cannot share between frames. Measured on an 8 s Walker2d episode: 200 px,
    // 10 frames/s, 32 colours, no dithering 554 KB; 320 px, 25/s, 64 colours 2.4 MB.
    const std::string rate = fps > 10 ? "fps=10," : "";
    args.insert(args.end(),
                {"-vf",
                 rate + "scale='min(200,iw)':-1:flags=area,split[a][b];[a]palettegen=max_colors=32:"
                        "stats_mode=diff[p];[b][p]paletteuse=dither=none:diff_mode=rectangle",
                 "-loop", "0", "-f", "gif"});
  }
  args.push_back(temp_);

  // Close-on-exec: another ffmpeg started later must not hold this one's pipe open (it would
  // never see the end of its input).
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("video: cannot make a pipe to ffmpeg");
  // A write to an ffmpeg that died must fail (and be reported), not kill this process.
  std::signal(SIGPIPE, SIG_IGN);
  pid_ = ::fork();
  if (pid_ == 0) {
    ::dup2(fds[0], 0);
    ::close(fds[0]);
    ::close(fds[1]);
    const int log = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log >= 0) {
      ::dup2(log, 1);
      ::dup2(log, 2);
    }
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(fds[0]);
  if (pid_ < 0) {
    ::close(fds[1]);
    throw std::runtime_error("video: cannot start ffmpeg");
  }
  pipe_ = ::fdopen(fds[1], "w");
}

void VideoWriter::add(const Frame& frame) {
  if (!pipe_) throw std::logic_error("video: add after close");
  if (frame.width != width_ || frame.height != height_) {
    throw std::invalid_argument("video: a frame of another size");
  }
  if (std::fwrite(frame.rgb.data(), 1, frame.rgb.size(), pipe_) != frame.rgb.size()) {
    throw std::runtime_error("video: ffmpeg stopped reading (" + last_line(log_) + ")");
  }
  ++frames_;
}

void VideoWriter::close() {
  if (!pipe_) return;
  const bool flushed = std::fclose(pipe_) == 0;
  pipe_ = nullptr;
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  const bool ok = flushed && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  const std::string why = ok ? "" : last_line(log_);
  ::unlink(log_.c_str());
  if (!ok || std::rename(temp_.c_str(), path_.c_str()) != 0) {
    ::unlink(temp_.c_str());
    throw std::runtime_error("video: " + path_ + ": ffmpeg failed (" +
                             (ok ? std::string("cannot rename into place") : why) + ")");
  }
}

VideoWriter::~VideoWriter() {
  if (!pipe_) return;
  std::fclose(pipe_);
  ::kill(pid_, SIGTERM);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  ::unlink(temp_.c_str());
  ::unlink(log_.c_str());
}

}  // namespace mdpo::env
