#include "gaitspace/base/png_file.h"

#include <cstdlib>

#include <lodepng.h>

#include "gaitspace/base/text_file.h"

namespace gaitspace::base {

Expected<std::string> EncodePng(std::span<const unsigned char> rgb, int width, int height) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<size_t>(3) * static_cast<size_t>(width) * static_cast<size_t>(height)) {
    return Error{"image size mismatch"};
  }
  unsigned char* out = nullptr;
  size_t size = 0;
  const unsigned err = lodepng_encode24(&out, &size, rgb.data(), static_cast<unsigned>(width), static_cast<unsigned>(height));
  if (err != 0) {
    std::free(out);
    return Error{std::string("PNG encoding failed: ") + lodepng_error_text(err)};
  }
  std::string bytes(reinterpret_cast<const char*>(out), size);
  std::free(out);
  return bytes;
}

Status WritePngFile(const std::string& path, std::span<const unsigned char> rgb, int width, int height) {
  Expected<std::string> png = EncodePng(rgb, width, height);
  if (!png) return Error{path + ": " + png.error()};
  return WriteTextFile(path, *png);
}

Expected<RgbImage> ReadPngFile(const std::string& path) {
  unsigned char* data = nullptr;
  unsigned w = 0, h = 0;
  const unsigned err = lodepng_decode24_file(&data, &w, &h, path.c_str());
  if (err) {
    std::free(data);
    return Error{path + ": cannot read PNG: " + lodepng_error_text(err)};
  }
  RgbImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.rgb.assign(data, data + static_cast<size_t>(3) * w * h);
  std::free(data);
  return img;
}

}  // namespace gaitspace::base
