// Shapes in weight space: what a sweep samples, what a plot selects, what a report finds.
//
// A shape is a kind from the registry (line, direction, grid, samples) and its argument, the
// text after its flag: `--line A:B`, `--direction G`, `--grid A,B`, `--samples N`. One type does
// everything a tool needs of it:
//
//   Parse / Format   argument text <-> shape (Format(Parse(x)) == x for a well-formed x)
//   Sample           the points of the shape over a WeightRange (weight_sampler.h's WeightPoint)
//   Locate/Contains  where a row's weights lie on the shape, if they do (plots, reports)
//   Labels           its name and the axis texts of its chart
//
// The weights are those of gait::BlendGaits (weight_sampler.h). A kind has `dims` parameters:
// 1 is a curve over t (line: w_A = 1 - t, w_B = t; direction: w_G = t), 2 a surface over (s, t)
// (grid: w_A = s, w_B = t), 0 scattered points (samples: Halton points in a box). Every weight
// not named by the shape is 0 on it. A new kind is one entry of weight_shape_kinds.cc and its
// test: sweep, plot, experiment configs, summaries and reports take it from the registry.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/weight_sampler.h"
#include "gaitspace/base/expected.h"

namespace gaitspace::experiments {

// A shape's texts, for charts and reports (`gaits` are the shape's own gait names).
struct ShapeLabels {
  struct Marker {
    double x = 0, y = 0;  // parameter space (t, or (s, t))
    std::string label;
  };
  std::string name;     // "normal -> tired", "w_tired", "normal x tired"
  std::string caption;  // "line normal:tired", "w_tired", "grid normal,tired"
  std::string x_label, y_label;  // y_label: surfaces only
  std::vector<Marker> markers;   // the gaits it passes through
  std::vector<std::pair<Marker, Marker>> segments;  // surfaces: the hull of its gaits
};

// One registered kind. Plain data and plain functions, so that the registry is a constant table.
struct WeightShapeKind {
  std::string_view name;        // "line": flag --line, a summary's and a config's mode
  std::string_view argument;    // "A:B": the argument's form, for errors
  std::string_view sweep_help;  // `sweep --line`'s help
  std::string_view plot_help;   // `plot --line`'s help; empty: not plottable (dims 0)
  char separator = 0;           // between gait names in the argument; 0: one name
  int num_gaits = 0;            // gait names in the argument; 0: the argument is a point count
  int dims = 0;                 // parameters: 1 curve, 2 surface, 0 scattered points

  // Appends the points (num_gaits weights each, every one zero but those of `cols`) for the
  // shape's columns `cols` over `range` (dims 1, 2) or `count` points in the box range^n (dims 0);
  // an error (without the flag) when the kind cannot sample so many gaits.
  Status (*sample)(std::span<const int> cols, size_t num_gaits, const WeightRange& range, int count,
                 std::vector<std::vector<double>>* points) = nullptr;
  // The parameters of `weights` if the point lies on the shape over `cols`; dims 0: never.
  std::optional<std::array<double, 2>> (*locate)(std::span<const int> cols, std::span<const double> weights) = nullptr;
  ShapeLabels (*labels)(std::span<const std::string> gaits) = nullptr;
};

// Every kind, in flag order (the order of `sweep --help`).
std::span<const WeightShapeKind> AllWeightShapes();
// The kind of that name, or nullptr.
const WeightShapeKind* FindWeightShape(std::string_view name);
// "--line, --direction, --grid, --samples" (plottable only: those with a plot_help).
std::string WeightShapeFlags(bool plottable_only = false);
// The plottable flags with their arguments, for a hint: "--line A:B, --direction G or --grid A,B".
std::string PlotShapeChoices();

struct WeightShape {
  const WeightShapeKind* kind = nullptr;
  std::vector<std::string> gaits;  // (kind->num_gaits), distinct
  int count = 0;                   // points, when kind->num_gaits == 0: 1..kMaxPoints

  // "A:B" for kind line, ...; errors name the flag: "--line: 'a' is not A:B".
  static Expected<WeightShape> Parse(const WeightShapeKind& kind, std::string_view argument);
  // The shape of `kind` over the gaits names[cols[i]] (the inverse of Columns).
  static WeightShape OverColumns(const WeightShapeKind& kind, std::span<const std::string> names, std::span<const int> cols);
  std::string Flag() const;                 // "--line"
  std::string Format() const;               // the argument
  std::vector<std::string> Args() const;    // {Flag(), Format()}: a sweep's or plot's selection
  // The range suits the shape: finite, LO <= HI, a step for curves and surfaces, at most
  // kMaxPoints points; a count in 1..kMaxPoints for scattered points.
  bool IsValid(const WeightRange& range, std::string* error) const;
  // The columns of the shape's gaits in `names`; unknown gait: "--line: unknown gait 'x' (the
  // `holder` has: a, b)".
  Expected<std::vector<int>> Columns(std::span<const std::string> names, std::string_view holder = "set") const;
  // The points, ids 0..n-1, keyed by `names` (every gait of the set, in its order).
  Expected<std::vector<WeightPoint>> Sample(std::span<const std::string> names, const WeightRange& range) const;
  // Where `weights` lie on the shape over `cols` (from Columns); nullopt off it.
  std::optional<std::array<double, 2>> Locate(std::span<const int> cols, std::span<const double> weights) const;
  bool Contains(std::span<const int> cols, std::span<const double> weights) const {
    return Locate(cols, weights).has_value();
  }
  ShapeLabels Labels() const { return kind->labels(gaits); }
};

}  // namespace gaitspace::experiments
