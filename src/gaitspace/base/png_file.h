// PNG files, 8-bit RGB, rows top-down (lodepng): the one encoder behind plots and rendered
// frames. Files are written atomically (text_file.h). Errors name the file.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "gaitspace/base/expected.h"

namespace gaitspace::base {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  // (3 x width x height), rows top-down
};

// The PNG file's bytes of rgb (3 x width x height bytes, rows top-down).
Expected<std::string> EncodePng(std::span<const unsigned char> rgb, int width, int height);
// Writes rgb (as EncodePng) to `path`, atomically.
Status WritePngFile(const std::string& path, std::span<const unsigned char> rgb, int width, int height);
// Reads an 8-bit RGB PNG (any PNG lodepng decodes, converted).
Expected<RgbImage> ReadPngFile(const std::string& path);

}  // namespace gaitspace::base
