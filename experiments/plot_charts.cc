#include "experiments/plot_charts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gaitspace::experiments {

namespace {

constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kGrey{190, 190, 190};
constexpr Rgb kLightGrey{235, 235, 235};
constexpr Rgb kGreen{0, 150, 60};
constexpr Rgb kRed{210, 40, 40};
constexpr Rgb kWhite{255, 255, 255};
constexpr double kLabelSize = 13, kTickSize = 11, kTitleSize = 14;

struct Frame {  // the plot area in pixels
  double left, top, right, bottom;
};

std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Ticks at 1, 2 or 5 x 10^k covering [lo, hi], about `want` of them.
std::vector<double> NiceTicks(double lo, double hi, int want) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / want, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1) ticks.push_back(k * step + 0.0);
  return ticks;
}

// Viridis at 5 stops (matplotlib's colormap, sampled at 0, 0.25, 0.5, 0.75, 1), linear between.
Rgb Viridis(double u) {
  static constexpr Rgb kStops[] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  u = std::clamp(u, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(u));
  const double f = u - i;
  auto mix = [&](uint8_t a, uint8_t b) { return static_cast<uint8_t>(std::lround(a + f * (b - a))); };
  return {mix(kStops[i].r, kStops[i + 1].r), mix(kStops[i].g, kStops[i + 1].g), mix(kStops[i].b, kStops[i + 1].b)};
}

double Map(double v, double lo, double hi, double a, double b) { return hi > lo ? a + (v - lo) / (hi - lo) * (b - a) : (a + b) / 2; }

// Frame, ticks, tick labels and axis labels.
void DrawAxes(PlotCanvas& c, const Frame& f, double xlo, double xhi, double ylo, double yhi, const std::string& xl,
              const std::string& yl, const std::string& title) {
  c.Line(f.left, f.bottom, f.right, f.bottom, 1, kBlack);
  c.Line(f.left, f.top, f.left, f.bottom, 1, kBlack);
  for (double t : NiceTicks(xlo, xhi, 6)) {
    const double x = Map(t, xlo, xhi, f.left, f.right);
    c.Line(x, f.bottom, x, f.bottom + 5, 1, kBlack);
    c.Text(x, f.bottom + 18, Short(t), kTickSize, TextAnchor::kMiddle);
  }
  for (double t : NiceTicks(ylo, yhi, 6)) {
    const double y = Map(t, ylo, yhi, f.bottom, f.top);
    c.Line(f.left - 5, y, f.left, y, 1, kBlack);
    c.Text(f.left - 8, y + 4, Short(t), kTickSize, TextAnchor::kEnd);
  }
  c.Text((f.left + f.right) / 2, f.bottom + 40, xl, kLabelSize, TextAnchor::kMiddle);
  c.Text(f.left - 52, (f.top + f.bottom) / 2, yl, kLabelSize, TextAnchor::kMiddle, true);
  c.Text((f.left + f.right) / 2, f.top - 14, title, kTitleSize, TextAnchor::kMiddle);
}

}  // namespace

std::vector<double> PlausibilityChanges(const std::vector<double>& t, const std::vector<bool>& plausible) {
  std::vector<double> out;
  for (size_t i = 1; i < t.size() && i < plausible.size(); ++i) {
    if (plausible[i] != plausible[i - 1]) out.push_back((t[i] + t[i - 1]) / 2);
  }
  return out;
}

PlotCanvas DrawHeatMap(const HeatMapChart& ch) {
  PlotCanvas c(760, 600);
  const Frame f{80, 40, 600, 520};
  const size_t nx = ch.xs.size(), ny = ch.ys.size();
  auto edge = [](const std::vector<double>& v, size_t i) {  // boundary i between cells i-1 and i
    if (v.size() == 1) return v[0] + (i == 0 ? -0.5 : 0.5);
    if (i == 0) return v[0] - (v[1] - v[0]) / 2;
    if (i == v.size()) return v.back() + (v.back() - v[v.size() - 2]) / 2;
    return (v[i - 1] + v[i]) / 2;
  };
  const double xlo = edge(ch.xs, 0), xhi = edge(ch.xs, nx), ylo = edge(ch.ys, 0), yhi = edge(ch.ys, ny);
  double vlo = INFINITY, vhi = -INFINITY;
  for (const std::optional<double>& v : ch.values) {
    if (v && std::isfinite(*v)) vlo = std::min(vlo, *v), vhi = std::max(vhi, *v);
  }
  if (!(vlo <= vhi)) vlo = 0, vhi = 1;
  // Far-off blends would flatten the colours near the threshold, where the boundary is: the
  // scale ends at kClipTimes the threshold and anything above takes the top colour.
  constexpr double kClipTimes = 3;
  const bool clipped = ch.threshold && *ch.threshold > 0 && vhi > kClipTimes * *ch.threshold;
  if (clipped) vhi = kClipTimes * *ch.threshold;
  auto px = [&](double x) { return Map(x, xlo, xhi, f.left, f.right); };
  auto py = [&](double y) { return Map(y, ylo, yhi, f.bottom, f.top); };
  for (size_t iy = 0; iy < ny; ++iy) {
    for (size_t ix = 0; ix < nx; ++ix) {
      const std::optional<double>& v = ch.values[iy * nx + ix];
      const Rgb fill = ch.plausible[iy * nx + ix] < 0 ? kLightGrey
                       : v && std::isfinite(*v) ? Viridis(Map(*v, vlo, vhi, 0, 1))
                                                : kGrey;
      c.Rect(px(edge(ch.xs, ix)), py(edge(ch.ys, iy)), px(edge(ch.xs, ix + 1)), py(edge(ch.ys, iy + 1)), fill);
    }
  }
  // The plausible boundary: every edge between a plausible cell and one that is not (or the
  // grid's border next to a plausible cell is left open: the region may go on outside).
  auto is_plausible = [&](size_t ix, size_t iy) { return ch.plausible[iy * nx + ix] == 1; };
  for (size_t iy = 0; iy < ny; ++iy) {
    for (size_t ix = 0; ix < nx; ++ix) {
      if (ix + 1 < nx && is_plausible(ix, iy) != is_plausible(ix + 1, iy)) {
        const double x = px(edge(ch.xs, ix + 1));
        c.Line(x, py(edge(ch.ys, iy)), x, py(edge(ch.ys, iy + 1)), 3, kWhite);
      }
      if (iy + 1 < ny && is_plausible(ix, iy) != is_plausible(ix, iy + 1)) {
        const double y = py(edge(ch.ys, iy + 1));
        c.Line(px(edge(ch.xs, ix)), y, px(edge(ch.xs, ix + 1)), y, 3, kWhite);
      }
    }
  }
  for (const auto& [a, b] : ch.segments) c.Line(px(a.x), py(a.y), px(b.x), py(b.y), 1.5, kRed, 6);
  for (const PlotMarker& m : ch.markers) {
    c.Circle(px(m.x), py(m.y), 5, kRed, kWhite);
    c.Text(px(m.x) + 8, py(m.y) - 6, m.label, kTickSize, TextAnchor::kStart, false, kWhite);
  }
  DrawAxes(c, f, xlo, xhi, ylo, yhi, ch.x_label, ch.y_label, ch.title);
  // Colour bar with the threshold.
  const Frame bar{640, f.top, 660, f.bottom};
  constexpr int kSteps = 64;
  for (int k = 0; k < kSteps; ++k) {
    const double y0 = Map(k, 0, kSteps, bar.bottom, bar.top), y1 = Map(k + 1, 0, kSteps, bar.bottom, bar.top);
    c.Rect(bar.left, y1, bar.right, y0, Viridis((k + 0.5) / kSteps));
  }
  for (double t : NiceTicks(vlo, vhi, 5)) {
    const double y = Map(t, vlo, vhi, bar.bottom, bar.top);
    c.Line(bar.right, y, bar.right + 4, y, 1, kBlack);
    c.Text(bar.right + 6, y + 4, Short(t), kTickSize);
  }
  if (ch.threshold && *ch.threshold >= vlo && *ch.threshold <= vhi) {
    const double y = Map(*ch.threshold, vlo, vhi, bar.bottom, bar.top);
    c.Line(bar.left - 4, y, bar.right + 4, y, 2, kRed);
  }
  c.Text(bar.left - 8, (bar.top + bar.bottom) / 2, ch.value_label + (clipped ? " (top colour: >= 3x threshold)" : ""),
         kLabelSize, TextAnchor::kMiddle, true);
  c.Text(f.left, f.bottom + 62, "white line: plausible boundary; grey: not measured; red line on the bar: threshold",
         kTickSize);
  return c;
}

PlotCanvas DrawCurve(const CurveChart& ch) {
  PlotCanvas c(760, 520);
  const Frame f{90, 40, 720, 440};
  double tlo = ch.t.empty() ? 0 : ch.t.front(), thi = ch.t.empty() ? 1 : ch.t.back();
  if (!(thi > tlo)) tlo -= 0.5, thi += 0.5;
  double vlo = INFINITY, vhi = -INFINITY;
  for (const std::optional<double>& v : ch.value) {
    if (v && std::isfinite(*v)) vlo = std::min(vlo, *v), vhi = std::max(vhi, *v);
  }
  double top_level = 0;
  for (const CurveLevel& l : ch.thresholds) vlo = std::min(vlo, l.y), vhi = std::max(vhi, l.y), top_level = std::max(top_level, l.y);
  if (!(vlo <= vhi)) vlo = 0, vhi = 1;
  // Far-off points (a blend pushed well past its limit) would flatten the curve where the limit
  // is: the scale ends at kClipTimes the highest threshold and such points sit on the top edge.
  constexpr double kClipTimes = 4;
  const bool clipped = top_level > 0 && vhi > kClipTimes * top_level && vlo < top_level;
  if (clipped) vhi = kClipTimes * top_level;
  const double pad = vhi > vlo ? 0.05 * (vhi - vlo) : 0.5;
  vlo -= pad, vhi += pad;
  auto px = [&](double t) { return Map(t, tlo, thi, f.left, f.right); };
  auto py = [&](double v) { return Map(std::min(v, vhi), vlo, vhi, f.bottom, f.top); };
  for (double x : PlausibilityChanges(ch.t, ch.plausible)) {
    c.Line(px(x), f.top, px(x), f.bottom, 1.5, kBlack, 5);
    const bool right = px(x) > f.left + 0.8 * (f.right - f.left);  // label on the side with room
    c.Text(px(x) + (right ? -4 : 4), f.top + 14, "limit ~" + Short(x), kTickSize,
           right ? TextAnchor::kEnd : TextAnchor::kStart);
  }
  for (const CurveLevel& l : ch.thresholds) {
    c.Line(f.left, py(l.y), f.right, py(l.y), 1.5, kRed, 8);
    c.Text(f.right - 4, py(l.y) - 5, l.label, kTickSize, TextAnchor::kEnd, false, kRed);
  }
  for (size_t i = 1; i < ch.t.size(); ++i) {
    if (ch.value[i] && ch.value[i - 1]) c.Line(px(ch.t[i - 1]), py(*ch.value[i - 1]), px(ch.t[i]), py(*ch.value[i]), 1.5, kGrey);
  }
  for (size_t i = 0; i < ch.t.size(); ++i) {
    if (ch.value[i]) c.Circle(px(ch.t[i]), py(*ch.value[i]), 4, ch.plausible[i] ? kGreen : kRed, kBlack);
  }
  for (const PlotMarker& m : ch.markers) {
    if (m.x < tlo || m.x > thi) continue;
    c.Line(px(m.x), f.bottom, px(m.x), f.bottom - 10, 2, kBlack);
    c.Text(px(m.x), f.bottom - 14, m.label, kTickSize, TextAnchor::kMiddle);
  }
  DrawAxes(c, f, tlo, thi, vlo, vhi, ch.x_label, ch.y_label, ch.title);
  c.Text(f.left, f.bottom + 62,
         std::string("green: plausible, red: not; dashed red: threshold; dashed black: limit") +
             (clipped ? "; points above the scale sit on its top edge" : ""),
         kTickSize);
  return c;
}

PlotCanvas DrawBars(const BarChart& ch) {
  static constexpr Rgb kSeries[] = {{59, 82, 139}, {94, 201, 98}, {210, 120, 40}, {150, 60, 150}};
  constexpr size_t kMaxSeries = sizeof kSeries / sizeof kSeries[0];
  const size_t ns = std::min(ch.series.size(), kMaxSeries), nc = ch.categories.size();
  PlotCanvas c(std::max(420, static_cast<int>(120 + 70 * nc)), 400);
  const Frame f{80, 40, c.width() - 20.0, 320};
  double vhi = 0;
  for (size_t s = 0; s < ns; ++s) {
    for (const std::optional<double>& v : ch.series[s].values) {
      if (v && std::isfinite(*v)) vhi = std::max(vhi, *v);
    }
  }
  if (!(vhi > 0)) vhi = 1;
  vhi *= 1.08;
  const double slot = nc ? (f.right - f.left) / static_cast<double>(nc) : 1, bar = 0.8 * slot / std::max<size_t>(ns, 1);
  for (size_t k = 0; k < nc; ++k) {
    const double x0 = f.left + k * slot + 0.1 * slot;
    for (size_t s = 0; s < ns; ++s) {
      const std::vector<std::optional<double>>& vals = ch.series[s].values;
      if (k >= vals.size() || !vals[k] || !std::isfinite(*vals[k])) continue;
      const double v = std::max(0.0, *vals[k]);
      c.Rect(x0 + s * bar, Map(v, 0, vhi, f.bottom, f.top), x0 + (s + 1) * bar - 1, f.bottom, kSeries[s]);
    }
    c.Text(f.left + (k + 0.5) * slot, f.bottom + 16, ch.categories[k], kTickSize, TextAnchor::kMiddle);
  }
  c.Line(f.left, f.bottom, f.right, f.bottom, 1, kBlack);
  c.Line(f.left, f.top, f.left, f.bottom, 1, kBlack);
  for (double t : NiceTicks(0, vhi, 5)) {
    const double y = Map(t, 0, vhi, f.bottom, f.top);
    c.Line(f.left - 5, y, f.left, y, 1, kBlack);
    c.Text(f.left - 8, y + 4, Short(t), kTickSize, TextAnchor::kEnd);
  }
  c.Text(f.left - 52, (f.top + f.bottom) / 2, ch.y_label, kLabelSize, TextAnchor::kMiddle, true);
  c.Text((f.left + f.right) / 2, f.top - 14, ch.title, kTitleSize, TextAnchor::kMiddle);
  double lx = f.left;
  for (size_t s = 0; s < ns; ++s) {  // legend below the axis
    c.Rect(lx, f.bottom + 40, lx + 12, f.bottom + 52, kSeries[s]);
    c.Text(lx + 16, f.bottom + 51, ch.series[s].label, kTickSize);
    lx += 30 + 7.0 * ch.series[s].label.size();
  }
  return c;
}

}  // namespace gaitspace::experiments
