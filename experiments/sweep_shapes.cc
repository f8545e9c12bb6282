#include "experiments/sweep_shapes.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace gaitspace::experiments {

namespace {

// Walks out from t = 0 over the rows of one way (ordered from the origin outwards).
WayLimit Walk(const std::vector<const PointResult*>& rows, const std::vector<double>& t, bool origin_plausible) {
  WayLimit w;
  w.points = static_cast<int>(rows.size());
  if (rows.empty()) return w;
  if (!origin_plausible) {
    w.status = WayStatus::kImplausibleAtOrigin;
    return w;
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i]->plausible()) {
      w.status = WayStatus::kLimit;
      w.first_implausible_t = t[i];
      w.first_implausible = rows[i];
      return w;
    }
    w.last_plausible_t = t[i];
    w.last_plausible = rows[i];
  }
  w.status = WayStatus::kPlausibleThroughout;
  return w;
}

void Finish(SweepLine& line) {
  std::vector<const PointResult*> up, down;
  std::vector<double> tu, td;
  for (size_t i = 0; i < line.rows.size(); ++i) {
    if (line.t[i] == 0) line.origin = line.rows[i];
    if (line.t[i] > 0) up.push_back(line.rows[i]), tu.push_back(line.t[i]);
  }
  for (size_t i = line.rows.size(); i-- > 0;) {
    if (line.t[i] < 0) down.push_back(line.rows[i]), td.push_back(line.t[i]);
  }
  const bool origin_ok = line.origin && line.origin->plausible();
  line.up = Walk(up, tu, origin_ok);
  line.down = Walk(down, td, origin_ok);
}

// The rows on `shape` over `cols`, keyed by t (the first row of each t, by ascending t).
SweepLine Collect(const ResultsCsvContents& csv, const WeightShape& shape, const std::vector<int>& cols) {
  std::vector<std::pair<double, const PointResult*>> at;
  std::set<double> seen;
  for (const PointResult& row : csv.rows) {
    const auto p = shape.Locate(cols, row.weights);
    if (!p) continue;
    const double t = (*p)[0] + 0.0;  // -0 -> +0
    if (seen.insert(t).second) at.emplace_back(t, &row);
  }
  std::stable_sort(at.begin(), at.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  SweepLine line;
  line.shape = shape;
  line.name = shape.Labels().name;
  for (const auto& [t, row] : at) {
    line.t.push_back(t);
    line.rows.push_back(row);
  }
  return line;
}

// Every k columns of n, ascending, in lexicographic order.
std::vector<std::vector<int>> Combinations(int n, int k) {
  std::vector<std::vector<int>> out;
  std::vector<int> c;
  auto rec = [&](auto& self, int from) -> void {
    if (static_cast<int>(c.size()) == k) {
      out.push_back(c);
      return;
    }
    for (int i = from; i < n; ++i) {
      c.push_back(i);
      self(self, i + 1);
      c.pop_back();
    }
  };
  rec(rec, 0);
  return out;
}

}  // namespace

const char* WayStatusName(WayStatus status) {
  switch (status) {
    case WayStatus::kLimit: return "limit";
    case WayStatus::kPlausibleThroughout: return "plausible throughout";
    case WayStatus::kImplausibleAtOrigin: return "implausible at the origin";
    case WayStatus::kNoPoints: return "no points";
  }
  return "";
}

SweepShapes FindSweepShapes(const ResultsCsvContents& csv, int min_line_points) {
  SweepShapes out;
  const int n = static_cast<int>(csv.gait_names.size());
  std::vector<const WeightShapeKind*> curves;
  for (const WeightShapeKind& kind : AllWeightShapes()) {
    if (kind.dims == 1) curves.push_back(&kind);
  }
  std::stable_sort(curves.begin(), curves.end(), [](const auto* p, const auto* q) { return p->num_gaits < q->num_gaits; });
  for (const WeightShapeKind* kind : curves) {
    // First every set of columns with enough points, counting the curves each gait is on; then
    // each two-gait curve from the gait on more of them (its rows are the same either way).
    std::vector<std::vector<int>> found;
    std::vector<int> on_curves(static_cast<size_t>(n), 0);
    for (std::vector<int>& cols : Combinations(n, kind->num_gaits)) {
      if (static_cast<int>(Collect(csv, WeightShape::OverColumns(*kind, csv.gait_names, cols), cols).t.size()) < min_line_points) continue;
      for (int c : cols) ++on_curves[static_cast<size_t>(c)];
      found.push_back(std::move(cols));
    }
    for (std::vector<int>& cols : found) {
      if (cols.size() == 2 && on_curves[static_cast<size_t>(cols[1])] > on_curves[static_cast<size_t>(cols[0])]) {
        std::swap(cols[0], cols[1]);
      }
      SweepLine line = Collect(csv, WeightShape::OverColumns(*kind, csv.gait_names, cols), cols);
      Finish(line);
      out.lines.push_back(std::move(line));
    }
  }
  for (const WeightShapeKind& kind : AllWeightShapes()) {
    if (kind.dims != 2) continue;
    for (const std::vector<int>& cols : Combinations(n, kind.num_gaits)) {
      const WeightShape shape = WeightShape::OverColumns(kind, csv.gait_names, cols);
      std::set<double> xs, ys;
      std::set<std::pair<double, double>> cells;
      for (const PointResult& r : csv.rows) {
        const auto p = shape.Locate(cols, r.weights);
        if (!p) continue;
        xs.insert((*p)[0] + 0.0);
        ys.insert((*p)[1] + 0.0);
        cells.insert({(*p)[0] + 0.0, (*p)[1] + 0.0});
      }
      if (xs.size() < 3 || ys.size() < 3 || 2 * cells.size() < xs.size() * ys.size()) continue;
      SweepGrid grid;
      grid.name = shape.Labels().name;
      grid.shape = shape;
      grid.a = cols[0];
      grid.b = cols[1];
      grid.points = static_cast<int>(cells.size());
      out.grids.push_back(std::move(grid));
    }
  }
  return out;
}

}  // namespace gaitspace::experiments
