// Image and video output of rendered frames: PNG through lodepng, video by piping raw RGB frames
// to the ffmpeg program (H.264 in MP4, yuv420p so that every player opens it).
//
// Frames arrive as OpenGL gives them: RGB, rows bottom-up; both writers flip them.
#pragma once

#include <cstdio>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "gaitspace/base/expected.h"

namespace gaitspace::render {

// Writes rgb (3 x width x height bytes, rows bottom-up) as an 8-bit RGB PNG (base/png_file.h).
Status WritePng(const std::string& path, const std::vector<unsigned char>& rgb, int width, int height);

// The ffmpeg executable on PATH, if any.
std::optional<std::string> FindFfmpeg();

class VideoWriter {
 public:
  // Starts ffmpeg writing `path` (its extension picks the container). Errors: no ffmpeg on
  // PATH (one line saying so), ffmpeg not starting.
  static Expected<VideoWriter> Open(const std::string& path, int width, int height, double fps);
  VideoWriter(VideoWriter&& other) noexcept;
  VideoWriter& operator=(VideoWriter&&) = delete;
  ~VideoWriter();

  Status AddFrame(const std::vector<unsigned char>& rgb);  // (3 x width x height), rows bottom-up
  // Waits for ffmpeg; an error if it failed or the file is empty.
  Status Close();

 private:
  VideoWriter(std::FILE* pipe, std::string path, int width, int height)
      : pipe_(pipe), path_(std::move(path)), width_(width), height_(height) {}
  std::FILE* pipe_ = nullptr;
  std::string path_;
  int width_ = 0, height_ = 0;
};

}  // namespace gaitspace::render
