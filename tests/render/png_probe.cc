// png_probe: pixel statistics of rendered PNGs for the render and viewer tests (shell scripts).
//   png_probe stats FILE [X0 Y0 X1 Y1]   -> "W H chromatic distinct bluish" over the box
//   png_probe diff A B [X0 Y0 X1 Y1]     -> pixels whose colour differs by more than 24 in a channel
//   png_probe count FILE R G B TOL [X0 Y0 X1 Y1] -> pixels within TOL of (R, G B) in every channel
// chromatic: pixels whose channels spread by more than kChromaSpread (the floor and the background are
// grey, the humanoid's capsules and soles are coloured); bluish: blue above red by more than 40
// (ImGui's sliders and title bar); distinct: distinct colours. The box is in pixels, top-left
// origin, X1 Y1 exclusive; default the whole image.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "gaitspace/base/png_file.h"

namespace {

// The floor and the sky are lit grey (r = g = b within 1-2 levels); the humanoid's capsules
// (rgba 0.7 0.6 0.5) spread by about 20 levels in shade.
constexpr int kChromaSpread = 12;

struct Box {
  int x0, y0, x1, y1;
};

Box ReadBox(int argc, char** argv, int first, const gaitspace::base::RgbImage& img) {
  Box b{0, 0, img.width, img.height};
  if (argc >= first + 4) {
    b = {std::atoi(argv[first]), std::atoi(argv[first + 1]), std::atoi(argv[first + 2]), std::atoi(argv[first + 3])};
  }
  b.x0 = std::clamp(b.x0, 0, img.width);
  b.x1 = std::clamp(b.x1, b.x0, img.width);
  b.y0 = std::clamp(b.y0, 0, img.height);
  b.y1 = std::clamp(b.y1, b.y0, img.height);
  return b;
}

const unsigned char* Pixel(const gaitspace::base::RgbImage& img, int x, int y) {
  return img.rgb.data() + 3 * (static_cast<size_t>(y) * static_cast<size_t>(img.width) + static_cast<size_t>(x));
}

int Fail(const std::string& what) {
  std::fprintf(stderr, "png_probe: %s\n", what.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    return Fail("usage: png_probe stats FILE [X0 Y0 X1 Y1] | diff A B [X0 Y0 X1 Y1] | count FILE R G B TOL [X0 Y0 X1 Y1]");
  }
  const std::string mode = argv[1];
  auto a = gaitspace::base::ReadPngFile(argv[2]);
  if (!a) return Fail(a.error());
  if (mode == "stats") {
    const Box b = ReadBox(argc, argv, 3, *a);
    long chromatic = 0, bluish = 0;
    std::set<int> colours;
    for (int y = b.y0; y < b.y1; ++y) {
      for (int x = b.x0; x < b.x1; ++x) {
        const unsigned char* p = Pixel(*a, x, y);
        const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
        chromatic += hi - lo > kChromaSpread;
        bluish += p[2] - p[0] > 40;
        colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
      }
    }
    std::printf("%d %d %ld %zu %ld\n", a->width, a->height, chromatic, colours.size(), bluish);
    return 0;
  }
  if (mode == "diff" && argc >= 4) {
    auto c = gaitspace::base::ReadPngFile(argv[3]);
    if (!c) return Fail(c.error());
    if (c->width != a->width || c->height != a->height) return Fail("images differ in size");
    const Box b = ReadBox(argc, argv, 4, *a);
    long differ = 0;
    for (int y = b.y0; y < b.y1; ++y) {
      for (int x = b.x0; x < b.x1; ++x) {
        const unsigned char* p = Pixel(*a, x, y);
        const unsigned char* q = Pixel(*c, x, y);
        differ += std::abs(p[0] - q[0]) > 24 || std::abs(p[1] - q[1]) > 24 || std::abs(p[2] - q[2]) > 24;
      }
    }
    std::printf("%ld\n", differ);
    return 0;
  }
  if (mode == "count" && argc >= 7) {
    const int want[3] = {std::atoi(argv[3]), std::atoi(argv[4]), std::atoi(argv[5])}, tol = std::atoi(argv[6]);
    const Box b = ReadBox(argc, argv, 7, *a);
    long near = 0;
    for (int y = b.y0; y < b.y1; ++y) {
      for (int x = b.x0; x < b.x1; ++x) {
        const unsigned char* p = Pixel(*a, x, y);
        near += std::abs(p[0] - want[0]) <= tol && std::abs(p[1] - want[1]) <= tol && std::abs(p[2] - want[2]) <= tol;
      }
    }
    std::printf("%ld\n", near);
    return 0;
  }
  return Fail("unknown mode " + mode);
}
