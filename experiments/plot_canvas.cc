#include "experiments/plot_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <stb/stb_easy_font.h>

#include "gaitspace/base/png_file.h"
#include "gaitspace/base/xml_escape.h"
#include "gaitspace/base/text_file.h"

namespace gaitspace::experiments {

namespace {

// stb_easy_font's glyphs are about 10 px from the top of a capital to below a descender.
constexpr double kFontPixels = 10.0;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string Hex(Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

class Raster {
 public:
  Raster(int w, int h) : w_(w), h_(h), px_(static_cast<size_t>(w) * h * 3, 255) {}
  void Fill(double x0, double y0, double x1, double y1, Rgb c) {
    const int ix0 = std::max(0, static_cast<int>(std::lround(std::min(x0, x1))));
    const int ix1 = std::min(w_, static_cast<int>(std::lround(std::max(x0, x1))));
    const int iy0 = std::max(0, static_cast<int>(std::lround(std::min(y0, y1))));
    const int iy1 = std::min(h_, static_cast<int>(std::lround(std::max(y0, y1))));
    for (int y = iy0; y < iy1; ++y) {
      for (int x = ix0; x < ix1; ++x) Set(x, y, c);
    }
  }
  void Disk(double cx, double cy, double r, Rgb c) {
    const int y0 = std::max(0, static_cast<int>(std::floor(cy - r))), y1 = std::min(h_ - 1, static_cast<int>(std::ceil(cy + r)));
    const int x0 = std::max(0, static_cast<int>(std::floor(cx - r))), x1 = std::min(w_ - 1, static_cast<int>(std::ceil(cx + r)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
        if (dx * dx + dy * dy <= r * r) Set(x, y, c);
      }
    }
  }
  std::vector<uint8_t> take() && { return std::move(px_); }

 private:
  void Set(int x, int y, Rgb c) {
    uint8_t* p = &px_[(static_cast<size_t>(y) * w_ + x) * 3];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
  int w_, h_;
  std::vector<uint8_t> px_;
};

double TextWidth(const std::string& text, double size) {
  std::string copy = text;
  return stb_easy_font_width(copy.data()) * size / kFontPixels;
}

}  // namespace

void PlotCanvas::Rect(double x0, double y0, double x1, double y1, Rgb fill) {
  items_.push_back({Kind::kRect, x0, y0, x1, y1, 0, 0, fill, fill, {}, TextAnchor::kStart, false});
}

void PlotCanvas::Line(double x0, double y0, double x1, double y1, double width, Rgb color, double dash) {
  items_.push_back({Kind::kLine, x0, y0, x1, y1, width, dash, color, color, {}, TextAnchor::kStart, false});
}

void PlotCanvas::Circle(double cx, double cy, double r, Rgb fill, Rgb stroke) {
  items_.push_back({Kind::kCircle, cx, cy, r, 0, 0, 0, fill, stroke, {}, TextAnchor::kStart, false});
}

void PlotCanvas::Text(double x, double y, const std::string& text, double size, TextAnchor anchor, bool vertical,
                      Rgb color) {
  items_.push_back({Kind::kText, x, y, 0, 0, size, 0, color, color, text, anchor, vertical});
}

std::string PlotCanvas::ToSvg() const {
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width_) + "\" height=\"" +
                  std::to_string(height_) + "\" viewBox=\"0 0 " + std::to_string(width_) + " " +
                  std::to_string(height_) + "\" font-family=\"sans-serif\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  for (const Item& it : items_) {
    switch (it.kind) {
      case Kind::kRect:
        s += "<rect x=\"" + Num(std::min(it.a, it.c)) + "\" y=\"" + Num(std::min(it.b, it.d)) + "\" width=\"" +
             Num(std::abs(it.c - it.a)) + "\" height=\"" + Num(std::abs(it.d - it.b)) + "\" fill=\"" + Hex(it.fill) +
             "\"/>\n";
        break;
      case Kind::kLine:
        s += "<line x1=\"" + Num(it.a) + "\" y1=\"" + Num(it.b) + "\" x2=\"" + Num(it.c) + "\" y2=\"" + Num(it.d) +
             "\" stroke=\"" + Hex(it.stroke) + "\" stroke-width=\"" + Num(it.width) + "\"" +
             (it.dash > 0 ? " stroke-dasharray=\"" + Num(it.dash) + "\"" : std::string()) + "/>\n";
        break;
      case Kind::kCircle:
        s += "<circle cx=\"" + Num(it.a) + "\" cy=\"" + Num(it.b) + "\" r=\"" + Num(it.c) + "\" fill=\"" + Hex(it.fill) +
             "\" stroke=\"" + Hex(it.stroke) + "\" stroke-width=\"1.5\"/>\n";
        break;
      case Kind::kText: {
        const char* anchor = it.anchor == TextAnchor::kStart ? "start" : it.anchor == TextAnchor::kMiddle ? "middle" : "end";
        s += "<text x=\"" + Num(it.a) + "\" y=\"" + Num(it.b) + "\" font-size=\"" + Num(it.width) +
             "\" text-anchor=\"" + anchor + "\" fill=\"" + Hex(it.fill) + "\"" +
             (it.vertical ? " transform=\"rotate(-90 " + Num(it.a) + " " + Num(it.b) + ")\"" : std::string()) + ">" +
             base::XmlEscape(it.text) + "</text>\n";
        break;
      }
    }
  }
  return s + "</svg>\n";
}

std::vector<uint8_t> PlotCanvas::Rasterize() const {
  Raster r(width_, height_);
  for (const Item& it : items_) {
    switch (it.kind) {
      case Kind::kRect:
        r.Fill(it.a, it.b, it.c, it.d, it.fill);
        break;
      case Kind::kLine: {
        const double len = std::hypot(it.c - it.a, it.d - it.b);
        const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
        for (int k = 0; k <= steps; ++k) {
          const double u = static_cast<double>(k) / steps;
          if (it.dash > 0 && static_cast<int>(std::floor(u * len / it.dash)) % 2 == 1) continue;
          r.Disk(it.a + u * (it.c - it.a), it.b + u * (it.d - it.b), std::max(0.5, it.width / 2), it.stroke);
        }
        break;
      }
      case Kind::kCircle:
        r.Disk(it.a, it.b, it.c + 0.75, it.stroke);
        r.Disk(it.a, it.b, std::max(0.0, it.c - 0.75), it.fill);
        break;
      case Kind::kText: {
        // Glyph quads from stb_easy_font (y down, origin at the top left of the line), scaled
        // so that kFontPixels becomes `size`, placed with the baseline at y.
        std::string copy = it.text;
        std::vector<char> buffer(copy.size() * 300 + 64);
        const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer.data(), static_cast<int>(buffer.size()));
        const double scale = it.width / kFontPixels;
        const double w = TextWidth(it.text, it.width);
        const double shift = it.anchor == TextAnchor::kStart ? 0 : it.anchor == TextAnchor::kMiddle ? -w / 2 : -w;
        const double top = -0.8 * it.width;  // the glyphs' cap height above the baseline
        const float* v = reinterpret_cast<const float*>(buffer.data());
        constexpr int kFloatsPerVertex = 4;  // x, y, z, colour (4 bytes)
        for (int q = 0; q < quads; ++q) {
          const float* quad = v + q * 4 * kFloatsPerVertex;
          const double qx0 = quad[0] * scale + shift, qy0 = quad[1] * scale + top;
          const double qx1 = quad[2 * kFloatsPerVertex] * scale + shift, qy1 = quad[2 * kFloatsPerVertex + 1] * scale + top;
          if (it.vertical) {  // (dx, dy) -> (dy, -dx) about the anchor
            r.Fill(it.a + qy0, it.b - qx0, it.a + qy1, it.b - qx1, it.fill);
          } else {
            r.Fill(it.a + qx0, it.b + qy0, it.a + qx1, it.b + qy1, it.fill);
          }
        }
        break;
      }
    }
  }
  return std::move(r).take();
}

Status PlotCanvas::Write(const std::string& path) const {
  auto ends_with = [&](const char* ext) {
    const std::string e = ext;
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends_with(".svg")) return base::WriteTextFile(path, ToSvg());
  if (!ends_with(".png")) return Error{path + ": the plot's file must end in .svg or .png"};
  const std::vector<uint8_t> px = Rasterize();
  return base::WritePngFile(path, px, width_, height_);
}

}  // namespace gaitspace::experiments
