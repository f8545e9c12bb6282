#include "gaitspace/render/image_output.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "gaitspace/base/png_file.h"

namespace gaitspace::render {

namespace {

// A path as one single-quoted shell word.
std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace

Status WritePng(const std::string& path, const std::vector<unsigned char>& rgb, int width, int height) {
  const size_t row = static_cast<size_t>(3) * static_cast<size_t>(width);
  if (rgb.size() != row * static_cast<size_t>(height)) return Error{path + ": frame size mismatch"};
  std::vector<unsigned char> top_down(rgb.size());
  for (int y = 0; y < height; ++y) {
    std::copy_n(rgb.begin() + static_cast<long>(row * static_cast<size_t>(height - 1 - y)), row,
                top_down.begin() + static_cast<long>(row * static_cast<size_t>(y)));
  }
  return base::WritePngFile(path, top_down, width, height);
}

std::optional<std::string> FindFfmpeg() {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(dir) / "ffmpeg";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return std::nullopt;
}

Expected<VideoWriter> VideoWriter::Open(const std::string& path, int width, int height, double fps) {
  const std::optional<std::string> ffmpeg = FindFfmpeg();
  if (!ffmpeg) {
    return Error{path + ": video output needs the ffmpeg program, which is not on PATH (install ffmpeg, or "
                        "write a .png)"};
  }
  std::ostringstream cmd;
  cmd << ShellQuote(*ffmpeg) << " -loglevel error -nostdin -y -f rawvideo -pixel_format rgb24 -video_size " << width
      << "x" << height << " -framerate " << fps
      << " -i - -vf vflip -c:v libx264 -preset veryfast -crf 20 -pix_fmt yuv420p -movflags +faststart "
      << ShellQuote(path);
  std::FILE* pipe = ::popen(cmd.str().c_str(), "w");
  if (!pipe) return Error{path + ": cannot start ffmpeg"};
  return VideoWriter(pipe, path, width, height);
}

VideoWriter::VideoWriter(VideoWriter&& other) noexcept
    : pipe_(std::exchange(other.pipe_, nullptr)),
      path_(std::move(other.path_)),
      width_(other.width_),
      height_(other.height_) {}

VideoWriter::~VideoWriter() {
  if (pipe_) ::pclose(pipe_);
}

Status VideoWriter::AddFrame(const std::vector<unsigned char>& rgb) {
  const size_t n = static_cast<size_t>(3) * static_cast<size_t>(width_) * static_cast<size_t>(height_);
  if (!pipe_ || rgb.size() != n) return Error{path_ + ": frame size mismatch"};
  if (std::fwrite(rgb.data(), 1, n, pipe_) != n) return Error{path_ + ": ffmpeg stopped reading frames"};
  return Status::Ok();
}

Status VideoWriter::Close() {
  if (!pipe_) return Error{path_ + ": video already closed"};
  const int status = ::pclose(std::exchange(pipe_, nullptr));
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return Error{path_ + ": ffmpeg failed"};
  std::error_code ec;
  if (std::filesystem::file_size(path_, ec) == 0 || ec) return Error{path_ + ": ffmpeg wrote no video"};
  return Status::Ok();
}

}  // namespace gaitspace::render
