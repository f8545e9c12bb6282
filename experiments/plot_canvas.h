// A plot drawn once, written as SVG text or as a PNG (issue 5: "a plausibility map as PNG and
// SVG").
//
// The canvas records primitives (filled rectangles, lines, circles, text) in pixel units, y
// down, and replays them into either form: SVG elements one for one, or its own small
// rasteriser (rectangles and disks filled exactly, lines as a trail of disks, text from
// stb_easy_font's quad glyphs scaled to the size asked for) encoded with lodepng. The two forms
// agree on geometry; PNG text is a blocky bitmap font. Output is a function of the primitives
// alone, so the same plot gives the same bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gaitspace/base/expected.h"

namespace gaitspace::experiments {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

enum class TextAnchor { kStart, kMiddle, kEnd };

class PlotCanvas {
 public:
  PlotCanvas(int width, int height) : width_(width), height_(height) {}
  int width() const { return width_; }
  int height() const { return height_; }

  void Rect(double x0, double y0, double x1, double y1, Rgb fill);
  // A line `width` px wide; dash > 0 draws dashes and gaps of that length.
  void Line(double x0, double y0, double x1, double y1, double width, Rgb color, double dash = 0);
  void Circle(double cx, double cy, double r, Rgb fill, Rgb stroke);
  // Text of `size` px height at (x, y) (the baseline); vertical turns it 90 degrees
  // counter-clockwise (reads bottom to top, for a y-axis label).
  void Text(double x, double y, const std::string& text, double size, TextAnchor anchor = TextAnchor::kStart,
            bool vertical = false, Rgb color = {});

  std::string ToSvg() const;
  // RGB pixels (height x width x 3), row-major, top row first.
  std::vector<uint8_t> Rasterize() const;
  // Writes SVG or PNG by the file's extension (.svg, .png); other extensions are an error.
  Status Write(const std::string& path) const;

 private:
  enum class Kind { kRect, kLine, kCircle, kText };
  struct Item {
    Kind kind;
    double a = 0, b = 0, c = 0, d = 0;  // rect corners, line ends, circle centre and radius
    double width = 0, dash = 0;         // line width and dash; text size
    Rgb fill, stroke;
    std::string text;
    TextAnchor anchor = TextAnchor::kStart;
    bool vertical = false;
  };
  int width_, height_;
  std::vector<Item> items_;
};

}  // namespace gaitspace::experiments
