// The registered weight shapes (weight_shape.h). A new kind: its functions here, one line in
// kKinds, and a test in tests/experiments/weight_shape_test.cc.
#include <cmath>
#include <iterator>

#include "experiments/weight_shape.h"

namespace gaitspace::experiments {

namespace {

constexpr double kOnLine = 1e-9;  // |w_A + w_B - 1| of a point on line A -> B: its weights are 1 - t and t

using Points = std::vector<std::vector<double>>;
using Params = std::optional<std::array<double, 2>>;

size_t At(std::span<const int> cols, size_t i) { return static_cast<size_t>(cols[i]); }

std::string Weight(const std::string& g) { return "w_" + g + " (weight of " + g + "'s deviation from the average)"; }

// line A:B: w_A = 1 - t, w_B = t (t = 0 is A, t = 1 is B).
Status LineSample(std::span<const int> cols, size_t n, const WeightRange& r, int, Points* out) {
  for (int i = 0; i < r.Count(); ++i) {
    std::vector<double>& w = out->emplace_back(n, 0.0);
    w[At(cols, 0)] = 1.0 - r.At(i);
    w[At(cols, 1)] = r.At(i);
  }
  return Status::Ok();
}
Params LineLocate(std::span<const int> cols, std::span<const double> w) {
  if (std::abs(w[At(cols, 0)] + w[At(cols, 1)] - 1) >= kOnLine) return std::nullopt;
  return std::array<double, 2>{w[At(cols, 1)], 0};
}
ShapeLabels LineLabels(std::span<const std::string> g) {
  ShapeLabels l;
  l.name = g[0] + " -> " + g[1];
  l.caption = "line " + g[0] + ":" + g[1];
  l.x_label = "t (w_" + g[0] + " = 1 - t, w_" + g[1] + " = t)";
  l.markers = {{0, 0, g[0]}, {1, 0, g[1]}};
  return l;
}

// direction G: w_G = t (the average moved t times G's deviation from it).
Status DirectionSample(std::span<const int> cols, size_t n, const WeightRange& r, int, Points* out) {
  for (int i = 0; i < r.Count(); ++i) out->emplace_back(n, 0.0)[At(cols, 0)] = r.At(i);
  return Status::Ok();
}
Params DirectionLocate(std::span<const int> cols, std::span<const double> w) {
  return std::array<double, 2>{w[At(cols, 0)], 0};
}
ShapeLabels DirectionLabels(std::span<const std::string> g) {
  ShapeLabels l;
  l.name = "w_" + g[0];
  l.caption = l.name;
  l.x_label = Weight(g[0]);
  l.markers = {{0, 0, "average"}, {1, 0, g[0]}};
  return l;
}

// grid A,B: w_A = s, w_B = t, s and t over the same range, s outer (row-major).
Status GridSample(std::span<const int> cols, size_t n, const WeightRange& r, int, Points* out) {
  for (int i = 0; i < r.Count(); ++i) {
    for (int j = 0; j < r.Count(); ++j) {
      std::vector<double>& w = out->emplace_back(n, 0.0);
      w[At(cols, 0)] = r.At(i);
      w[At(cols, 1)] = r.At(j);
    }
  }
  return Status::Ok();
}
Params GridLocate(std::span<const int> cols, std::span<const double> w) {
  return std::array<double, 2>{w[At(cols, 0)], w[At(cols, 1)]};
}
ShapeLabels GridLabels(std::span<const std::string> g) {
  ShapeLabels l;
  l.name = g[0] + " x " + g[1];
  l.caption = "grid " + g[0] + "," + g[1];
  l.x_label = Weight(g[0]);
  l.y_label = "w_" + g[1] + " (weight)";
  const ShapeLabels::Marker avg{0, 0, "average"}, a{1, 0, g[0]}, b{0, 1, g[1]};
  l.markers = {avg, a, b};
  l.segments = {{a, b}};
  return l;
}

// samples N: N points of the Halton sequence in the box [lo, hi]^n: coordinate d of point i
// (i = 1..N) is the radical inverse of i in the d-th prime base (2, 3, 5, ...), scaled to
// [lo, hi]; deterministic, low discrepancy.
constexpr int kPrimes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59,
                           61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};
Status HaltonSample(std::span<const int>, size_t n, const WeightRange& r, int count, Points* out) {
  if (n > std::size(kPrimes)) return Error{"at most " + std::to_string(std::size(kPrimes)) + " gaits"};
  for (int i = 1; i <= count; ++i) {
    std::vector<double>& w = out->emplace_back(n);
    for (size_t d = 0; d < n; ++d) w[d] = r.lo + (r.hi - r.lo) * RadicalInverse(static_cast<unsigned>(i), kPrimes[d]);
  }
  return Status::Ok();
}
Params Nowhere(std::span<const int>, std::span<const double>) { return std::nullopt; }
ShapeLabels HaltonLabels(std::span<const std::string>) {
  ShapeLabels l;
  l.name = "Halton samples";
  l.caption = l.name;
  return l;
}

constexpr WeightShapeKind kKinds[] = {
    {"line", "A:B", "A:B: w_A = 1 - t, w_B = t for t over --range", "A:B: plot the rows on the line from A to B", ':', 2, 1,
     LineSample, LineLocate, LineLabels},
    {"direction", "G", "NAME: w_NAME = t (the average moved along NAME's deviation)",
     "G: plot the rows along G's direction from the average", 0, 1, 1, DirectionSample, DirectionLocate, DirectionLabels},
    {"grid", "A,B", "A,B: w_A = s, w_B = t, s and t over --range", "A,B: plot the rows of the grid over A and B", ',', 2, 2,
     GridSample, GridLocate, GridLabels},
    {"samples", "N", "N Halton points in the box --range ^ gaits", "", 0, 0, 0, HaltonSample, Nowhere, HaltonLabels},
};

}  // namespace

std::span<const WeightShapeKind> AllWeightShapes() { return kKinds; }

}  // namespace gaitspace::experiments
