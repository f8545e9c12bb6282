// Files for the experiments tests: a fresh path in the test's temporary folder, and a file's
// bytes (the CSV comparisons are byte for byte).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_paths.h"

namespace gaitspace::experiments::testing {

// TempDir()/name, removed if it exists.
inline std::string FreshPath(const std::string& name) {
  const std::string p = gaitspace::testing::TempDir() + "/" + name;
  std::filesystem::remove(p);
  return p;
}

inline std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace gaitspace::experiments::testing
