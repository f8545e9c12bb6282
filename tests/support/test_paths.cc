#include "test_paths.h"

#include <algorithm>
#include <filesystem>
#include <unistd.h>

namespace gaitspace::testing {

std::string SharedClipsDir() { return GAITSPACE_SHARED_CLIPS_DIR; }

std::string SharedDataDir() { return std::filesystem::path(SharedClipsDir()).parent_path().string(); }

std::vector<std::string> BvhFilesIn(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".bvh") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> SharedClipPaths() { return BvhFilesIn(SharedClipsDir()); }

std::string SourceDir() { return GAITSPACE_SOURCE_DIR; }

std::string TempDir() {
  static const std::string dir = [] {
    const auto p = std::filesystem::temp_directory_path() / ("gaitspace-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return dir;
}

}  // namespace gaitspace::testing
