#include "test_paths.h"

#include <algorithm>
#include <filesystem>
#include <unistd.h>

namespace gaitspace::testing {

std::string SharedClipsDir() { return GAITSPACE_SHARED_CLIPS_DIR; }

std::vector<std::string> SharedClipPaths() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(SharedClipsDir(), ec)) {
    if (e.path().extension() == ".bvh") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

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
