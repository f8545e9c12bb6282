#include "experiments/plot_results.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "gaitspace/base/exact_number.h"
#include "experiments/plot_charts.h"
#include "gaitspace/physics/metrics.h"

namespace gaitspace::experiments {

namespace {

constexpr double kOnLine = 1e-9;  // |w_A + w_B - 1| of rows on one line (weight_shape_kinds.cc's)

// What to plot: a shape over its gait columns. A detected selection is `loose`: every row is on
// it, its parameters are its columns' weights, and it has no markers (the other weights vary).
struct Selection {
  WeightShape shape;
  std::vector<int> cols;
  bool loose = false;
};

Selection Loose(const char* kind, const ResultsCsvContents& csv, std::vector<int> cols) {
  WeightShape shape = WeightShape::OverColumns(*FindWeightShape(kind), csv.gait_names, cols);
  return Selection{std::move(shape), std::move(cols), true};
}

Expected<Selection> Select(const ResultsCsvContents& csv, const PlotRequest& r) {
  if (r.shape) {
    if (r.shape->kind->dims < 1 || r.shape->kind->dims > 2) return Error{r.shape->Flag() + ": cannot be plotted"};
    Expected<std::vector<int>> cols = r.shape->Columns(csv.gait_names, "sweep");
    if (!cols) return Error{r.source + ": " + cols.error()};
    return Selection{*r.shape, std::move(cols).value(), false};
  }
  std::vector<int> varying;
  for (size_t g = 0; g < csv.gait_names.size(); ++g) {
    for (const PointResult& row : csv.rows) {
      if (row.weights[g] != csv.rows.front().weights[g]) {
        varying.push_back(static_cast<int>(g));
        break;
      }
    }
  }
  if (varying.size() == 1) return Loose("direction", csv, {varying[0]});
  if (varying.size() == 2) {
    const int a = varying[0], b = varying[1];
    const double sum = csv.rows.front().weights[a] + csv.rows.front().weights[b];
    const bool line = std::all_of(csv.rows.begin(), csv.rows.end(), [&](const PointResult& row) {
      return std::abs(row.weights[a] + row.weights[b] - sum) < kOnLine;
    });
    return line ? Loose("direction", csv, {b}) : Loose("grid", csv, {a, b});
  }
  return Error{r.source + ": " + std::to_string(varying.size()) + " weight columns vary: give " + PlotShapeChoices() +
               " to choose what to plot"};
}

// The row's parameters on the selection, if it lies on it.
std::optional<std::array<double, 2>> Place(const PointResult& row, const Selection& s) {
  if (!s.loose) return s.shape.Locate(s.cols, row.weights);
  std::array<double, 2> p{};
  for (size_t i = 0; i < s.cols.size(); ++i) p[i] = row.weights[static_cast<size_t>(s.cols[i])];
  return p;
}

PlotMarker Marker(const ShapeLabels::Marker& m) { return {m.x, m.y, m.label}; }

std::string MetricLabel(const physics::MetricInfo& m) { return std::string(m.name) + " (" + std::string(m.unit) + ")"; }

}  // namespace

Expected<PlotOutcome> PlotResults(const ResultsCsvContents& csv, const PlotRequest& r) {
  const physics::MetricInfo* metric = physics::FindMetric(r.metric);
  if (!metric) {
    std::string all;
    for (const physics::MetricInfo& m : physics::AllMetrics()) all += (all.empty() ? "" : ", ") + std::string(m.name);
    return Error{"--metric: unknown metric '" + r.metric + "' (known: " + all + ")"};
  }
  const size_t mi = static_cast<size_t>(metric - physics::AllMetrics().data());
  if (csv.rows.empty()) return Error{r.source + ": no rows to plot"};
  Expected<Selection> sel = Select(csv, r);
  if (!sel) return std::move(sel).take_error();
  Expected<physics::ThresholdTable> table = MetadataThresholds(csv.metadata);
  if (!table) return Error{r.source + ":1: " + table.error()};
  const physics::Threshold* th = table->Find(metric->name);
  std::vector<std::pair<const PointResult*, std::array<double, 2>>> rows;
  for (const PointResult& row : csv.rows) {
    if (const auto p = Place(row, *sel)) rows.emplace_back(&row, *p);
  }
  if (rows.empty()) return Error{r.source + ": no row lies on the selection"};
  ShapeLabels labels = sel->shape.Labels();
  if (sel->loose) labels.markers.clear(), labels.segments.clear();
  PlotOutcome out;
  if (sel->shape.kind->dims == 2) {
    HeatMapChart ch;
    std::map<std::pair<double, double>, const PointResult*> at;
    for (const auto& [row, p] : rows) {
      const double x = p[0], y = p[1];
      at.emplace(std::make_pair(x, y), row);
      ch.xs.push_back(x);
      ch.ys.push_back(y);
    }
    for (std::vector<double>* v : {&ch.xs, &ch.ys}) {
      std::sort(v->begin(), v->end());
      v->erase(std::unique(v->begin(), v->end()), v->end());
    }
    int plausible = 0;
    for (double y : ch.ys) {
      for (double x : ch.xs) {
        const auto it = at.find({x, y});
        const PointResult* row = it == at.end() ? nullptr : it->second;
        ch.values.push_back(row ? row->metrics[mi] : std::nullopt);
        ch.plausible.push_back(row ? (row->plausible() ? 1 : 0) : -1);
        plausible += row && row->plausible();
      }
    }
    ch.x_label = labels.x_label;
    ch.y_label = labels.y_label;
    ch.value_label = MetricLabel(*metric);
    ch.title = std::string(metric->name) + " over " + labels.name + ": " + std::to_string(plausible) + " of " +
               std::to_string(rows.size()) + " plausible";
    if (th) ch.threshold = th->max ? th->max : th->min;
    for (const ShapeLabels::Marker& m : labels.markers) ch.markers.push_back(Marker(m));
    for (const auto& [p, q] : labels.segments) ch.segments.emplace_back(Marker(p), Marker(q));
    out.canvas = DrawHeatMap(ch);
    out.description = "heat map over " + labels.caption + ", " + std::to_string(rows.size()) + " points";
    return out;
  }
  // A curve over t.
  std::stable_sort(rows.begin(), rows.end(), [](const auto& p, const auto& q) { return p.second[0] < q.second[0]; });
  CurveChart ch;
  for (const auto& [row, p] : rows) {
    if (!ch.t.empty() && ch.t.back() == p[0]) continue;
    ch.t.push_back(p[0]);
    ch.value.push_back(row->metrics[mi]);
    ch.plausible.push_back(row->plausible());
  }
  if (th && th->max) ch.thresholds.push_back({*th->max, "max " + base::FormatExact(*th->max)});
  if (th && th->min) ch.thresholds.push_back({*th->min, "min " + base::FormatExact(*th->min)});
  ch.x_label = labels.x_label;
  for (const ShapeLabels::Marker& m : labels.markers) ch.markers.push_back(Marker(m));
  ch.y_label = MetricLabel(*metric);
  const std::vector<double> limits = PlausibilityChanges(ch.t, ch.plausible);
  ch.title = std::string(metric->name) + " along " + labels.name + ": " + std::to_string(limits.size()) +
             (limits.size() == 1 ? " limit" : " limits");
  out.canvas = DrawCurve(ch);
  out.description = "curve along " + labels.caption + ", " + std::to_string(ch.t.size()) + " points";
  return out;
}

}  // namespace gaitspace::experiments
