// Frames to a video file by Debian's ffmpeg, fed raw RGB through a pipe: H.264 in MP4 (yuv420p,
// what every player reads), a GIF small enough for a README (frames subsampled to at most
// 10 per second, scaled to at most 200 pixels wide, a 32-colour palette made for the clip), or
// a PNG of the last frame (a still).
// The file appears, complete, only when close() succeeds (written beside it, then renamed).
#pragma once

#include <sys/types.h>

#include <cstdio>
#include <string>

#include "mujoco_env/render.hpp"

namespace mdpo::env {

enum class VideoFormat { kMp4, kGif, kPng };

// ffmpeg's path on PATH; throws the one-line error of a missing ffmpeg (a run with
// --capture-video checks at its start).
std::string require_ffmpeg();

// The format a file name asks for (.mp4, .gif or .png); std::invalid_argument for any other.
VideoFormat video_format(const std::string& path);

class VideoWriter {
 public:
  // Starts ffmpeg for frames of width x height at fps frames per second. Throws
  // std::runtime_error, one line, if ffmpeg is not installed or cannot start.
  VideoWriter(const std::string& path, int width, int height, double fps);
  ~VideoWriter();  // without close(): ffmpeg is stopped and nothing is left behind
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void add(const Frame& frame);
  // Waits for ffmpeg and moves the file into place; throws if ffmpeg failed (its last words).
  void close();
  int frames() const { return frames_; }

 private:
  std::string path_, temp_, log_;
  int width_, height_;
  int frames_ = 0;
  pid_t pid_ = -1;
  std::FILE* pipe_ = nullptr;
};

}  // namespace mdpo::env
