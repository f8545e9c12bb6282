// The two charts of a sweep (issue 5, outputs), drawn on a PlotCanvas:
//
//   heat map (2-D grid): one cell per grid point coloured by a metric (viridis; grey where not
//     measured), the plausible boundary drawn as the cell edges between a plausible and an
//     implausible cell, markers (the input gaits) and dashed segments (their hull);
//   curve (1-D line or ray): the metric against t, each point green (plausible) or red, dashed
//     threshold lines, and the limits marked where plausibility changes between neighbours (the
//     scale ends at 4x the highest threshold: points beyond sit on the top edge);
//   bars (the report's fit fidelity per gait): grouped bars with a legend.
//
// Both have labelled axes with units and ticks at 1, 2 or 5 times a power of ten.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "experiments/plot_canvas.h"

namespace gaitspace::experiments {

struct PlotMarker {
  double x = 0, y = 0;
  std::string label;
};

struct HeatMapChart {
  std::string title;
  std::string x_label, y_label, value_label;  // value_label: "skate_m_per_m (m/m)"
  std::vector<double> xs, ys;                 // cell centres, ascending
  std::vector<std::optional<double>> values;  // (ys.size() x xs.size()), row-major, row = y
  std::vector<int> plausible;                 // (same): 1 plausible, 0 not, -1 no point there
  std::optional<double> threshold;            // marked on the colour bar
  std::vector<PlotMarker> markers;
  std::vector<std::pair<PlotMarker, PlotMarker>> segments;  // dashed
};

struct CurveLevel {
  double y = 0;
  std::string label;  // "max 0.45"
};

struct CurveChart {
  std::string title;
  std::string x_label, y_label;
  std::vector<double> t;                     // ascending
  std::vector<std::optional<double>> value;  // (t.size())
  std::vector<bool> plausible;               // (t.size())
  std::vector<CurveLevel> thresholds;
  std::vector<PlotMarker> markers;           // x only: labelled ticks (e.g. the input gaits)
};

struct BarSeries {
  std::string label;
  std::vector<std::optional<double>> values;  // (categories.size()); empty: not known
};

// Grouped bars: per category one bar per series, side by side, from 0 (values >= 0).
struct BarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;  // e.g. the gaits
  std::vector<BarSeries> series;        // at most 4 (colours)
};

PlotCanvas DrawHeatMap(const HeatMapChart& chart);
PlotCanvas DrawCurve(const CurveChart& chart);
PlotCanvas DrawBars(const BarChart& chart);

// The t half-way between neighbours whose plausibility differs (the limits a curve marks).
std::vector<double> PlausibilityChanges(const std::vector<double>& t, const std::vector<bool>& plausible);

}  // namespace gaitspace::experiments
