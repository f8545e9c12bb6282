#include "experiments/plot_results.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "gaitspace/base/exact_number.h"
#include "experiments/plot_charts.h"
#include "gaitspace/physics/metrics.h"

namespace gaitspace::experiments {

namespace {

constexpr double kOnLine = 1e-9;  // |w_A + w_B - 1| on a line: its weights are 1 - t and t

enum class Shape { kLine, kDirection, kGrid, kColumn };

struct Selection {
  Shape shape = Shape::kColumn;
  int a = -1, b = -1;  // gait columns (b unused for direction / column)
};

Expected<int> Column(const ResultsCsvContents& csv, const std::string& name, const std::string& what,
                     const std::string& source) {
  for (size_t i = 0; i < csv.gait_names.size(); ++i) {
    if (csv.gait_names[i] == name) return static_cast<int>(i);
  }
  std::string all;
  for (const std::string& n : csv.gait_names) all += (all.empty() ? "" : ", ") + n;
  return Error{source + ": " + what + ": unknown gait '" + name + "' (the sweep has: " + all + ")"};
}

Expected<Selection> Select(const ResultsCsvContents& csv, const PlotRequest& r) {
  auto pair = [&](const std::string& text, char sep, const std::string& what, Shape shape) -> Expected<Selection> {
    const size_t at = text.find(sep);
    if (at == std::string::npos) return Error{what + ": '" + text + "' is not A" + sep + "B"};
    Expected<int> a = Column(csv, text.substr(0, at), what, r.source);
    if (!a) return std::move(a).take_error();
    Expected<int> b = Column(csv, text.substr(at + 1), what, r.source);
    if (!b) return std::move(b).take_error();
    if (*a == *b) return Error{what + ": '" + text + "' names one gait twice"};
    return Selection{shape, *a, *b};
  };
  if (!r.line.empty()) return pair(r.line, ':', "--line", Shape::kLine);
  if (!r.grid.empty()) return pair(r.grid, ',', "--grid", Shape::kGrid);
  if (!r.direction.empty()) {
    Expected<int> g = Column(csv, r.direction, "--direction", r.source);
    if (!g) return std::move(g).take_error();
    return Selection{Shape::kDirection, *g, -1};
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
  if (varying.size() == 1) return Selection{Shape::kColumn, varying[0], -1};
  if (varying.size() == 2) {
    const int a = varying[0], b = varying[1];
    const double sum = csv.rows.front().weights[a] + csv.rows.front().weights[b];
    const bool line = std::all_of(csv.rows.begin(), csv.rows.end(), [&](const PointResult& row) {
      return std::abs(row.weights[a] + row.weights[b] - sum) < kOnLine;
    });
    return Selection{line ? Shape::kColumn : Shape::kGrid, line ? b : a, line ? -1 : b};
  }
  return Error{r.source + ": " + std::to_string(varying.size()) +
               " weight columns vary: give --line A:B, --direction G or --grid A,B to choose what to plot"};
}

// The row lies on the selection (explicit selections need every other weight 0).
bool OnSelection(const PointResult& row, const Selection& s) {
  if (s.shape == Shape::kColumn) return true;
  for (size_t g = 0; g < row.weights.size(); ++g) {
    const int gi = static_cast<int>(g);
    if (gi != s.a && gi != s.b && row.weights[g] != 0) return false;
  }
  return s.shape != Shape::kLine || std::abs(row.weights[s.a] + row.weights[s.b] - 1) < kOnLine;
}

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
  std::vector<const PointResult*> rows;
  for (const PointResult& row : csv.rows) {
    if (OnSelection(row, *sel)) rows.push_back(&row);
  }
  if (rows.empty()) return Error{r.source + ": no row lies on the selection"};
  const std::string& na = csv.gait_names[static_cast<size_t>(sel->a)];
  const bool others_zero = sel->shape != Shape::kColumn;
  PlotOutcome out;
  if (sel->shape == Shape::kGrid) {
    const std::string& nb = csv.gait_names[static_cast<size_t>(sel->b)];
    HeatMapChart ch;
    std::map<std::pair<double, double>, const PointResult*> at;
    for (const PointResult* row : rows) {
      const double x = row->weights[sel->a], y = row->weights[sel->b];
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
    ch.x_label = "w_" + na + " (weight of " + na + "'s deviation from the average)";
    ch.y_label = "w_" + nb + " (weight)";
    ch.value_label = MetricLabel(*metric);
    ch.title = std::string(metric->name) + " over " + na + " x " + nb + ": " + std::to_string(plausible) + " of " +
               std::to_string(rows.size()) + " plausible";
    if (th) ch.threshold = th->max ? th->max : th->min;
    if (others_zero) {
      const PlotMarker avg{0, 0, "average"}, ga{1, 0, na}, gb{0, 1, nb};
      ch.markers = {avg, ga, gb};
      ch.segments = {{ga, gb}};
    }
    out.canvas = DrawHeatMap(ch);
    out.description = "heat map over grid " + na + "," + nb + ", " + std::to_string(rows.size()) + " points";
    return out;
  }
  // A curve: x is t (line: w_B), w_G (direction) or the varying column.
  const int xcol = sel->shape == Shape::kLine ? sel->b : sel->a;
  std::stable_sort(rows.begin(), rows.end(),
                   [&](const PointResult* p, const PointResult* q) { return p->weights[xcol] < q->weights[xcol]; });
  CurveChart ch;
  for (const PointResult* row : rows) {
    if (!ch.t.empty() && ch.t.back() == row->weights[xcol]) continue;
    ch.t.push_back(row->weights[xcol]);
    ch.value.push_back(row->metrics[mi]);
    ch.plausible.push_back(row->plausible());
  }
  if (th && th->max) ch.thresholds.push_back({*th->max, "max " + base::FormatExact(*th->max)});
  if (th && th->min) ch.thresholds.push_back({*th->min, "min " + base::FormatExact(*th->min)});
  const std::string& nx = csv.gait_names[static_cast<size_t>(xcol)];
  if (sel->shape == Shape::kLine) {
    ch.x_label = "t (w_" + na + " = 1 - t, w_" + nx + " = t)";
    ch.markers = {{0, 0, na}, {1, 0, nx}};
  } else {
    ch.x_label = "w_" + nx + " (weight of " + nx + "'s deviation from the average)";
    if (others_zero) ch.markers = {{0, 0, "average"}, {1, 0, nx}};
  }
  ch.y_label = MetricLabel(*metric);
  const std::vector<double> limits = PlausibilityChanges(ch.t, ch.plausible);
  ch.title = std::string(metric->name) + " along " + (sel->shape == Shape::kLine ? na + " -> " + nx : "w_" + nx) + ": " +
             std::to_string(limits.size()) + (limits.size() == 1 ? " limit" : " limits");
  out.canvas = DrawCurve(ch);
  out.description = "curve along " + (sel->shape == Shape::kLine ? "line " + na + ":" + nx : "w_" + nx) + ", " +
                    std::to_string(ch.t.size()) + " points";
  return out;
}

}  // namespace gaitspace::experiments
