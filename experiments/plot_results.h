// A sweep's results CSV as a chart (issue 5, outputs): which rows to plot and along what.
//
// The selection is given (a weight shape: line A:B, direction G, grid A,B: the rows that lie on
// it, every other weight 0) or detected from the weight columns that vary over the rows: one column ->
// a curve over it; two whose sum is constant (a line sweep) -> a curve over the second; two
// otherwise -> a heat map over the grid. More vary (Halton samples, a limit search over many
// rays) -> an error asking for a selection. Thresholds are the ones recorded in the CSV's
// metadata (the sweep's table), the defaults if it has none; metric names and units are those of
// physics::AllMetrics().
#pragma once

#include <optional>
#include <string>

#include "experiments/plot_canvas.h"
#include "experiments/results_csv.h"
#include "experiments/weight_shape.h"

namespace gaitspace::experiments {

struct PlotRequest {
  std::string metric;                 // one of physics::AllMetrics()
  std::optional<WeightShape> shape;  // a curve or surface (dims 1, 2); none: detect
  std::string source;                 // the CSV's name, for titles and errors
};

struct PlotOutcome {
  PlotCanvas canvas{1, 1};
  std::string description;  // "curve along line normal:tired, 9 points" or "heat map over grid a,b, ..."
};

// Errors: unknown metric or gait, a shape that is not a curve or surface, no rows on the
// selection, weights that vary in more than two columns without a selection.
Expected<PlotOutcome> PlotResults(const ResultsCsvContents& csv, const PlotRequest& request);

}  // namespace gaitspace::experiments
