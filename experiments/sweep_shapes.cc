#include "experiments/sweep_shapes.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace gaitspace::experiments {

namespace {

constexpr double kOnLine = 1e-9;  // |w_A + w_B - 1| of a row on line A -> B (plot_results.cc's)

bool OthersZero(const PointResult& row, int a, int b) {
  for (size_t g = 0; g < row.weights.size(); ++g) {
    const int gi = static_cast<int>(g);
    if (gi != a && gi != b && row.weights[g] != 0) return false;
  }
  return true;
}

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

// The rows selected by `on`, keyed by t (first row of each t, by ascending t).
template <typename On, typename T>
SweepLine Collect(const ResultsCsvContents& csv, On on, T tof) {
  std::vector<std::pair<double, const PointResult*>> at;
  std::set<double> seen;
  for (const PointResult& row : csv.rows) {
    if (!on(row)) continue;
    const double t = tof(row) + 0.0;  // -0 -> +0
    if (seen.insert(t).second) at.emplace_back(t, &row);
  }
  std::stable_sort(at.begin(), at.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  SweepLine line;
  for (const auto& [t, row] : at) {
    line.t.push_back(t);
    line.rows.push_back(row);
  }
  return line;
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
  auto keep = [&](SweepLine line) {
    if (static_cast<int>(line.t.size()) < min_line_points) return;
    Finish(line);
    out.lines.push_back(std::move(line));
  };
  for (int g = 0; g < n; ++g) {
    SweepLine line = Collect(
        csv, [&](const PointResult& r) { return OthersZero(r, g, -1); }, [&](const PointResult& r) { return r.weights[g]; });
    line.name = "w_" + csv.gait_names[g];
    line.request.direction = csv.gait_names[g];
    keep(std::move(line));
  }
  // Each pair's rows once: the line A -> B and B -> A hold the same rows. The origin is the
  // gait on the most lines (a limit search from O has O on every one), ties the set's order.
  auto pair_line = [&](int a, int b) {
    SweepLine line = Collect(
        csv, [&](const PointResult& r) { return OthersZero(r, a, b) && std::abs(r.weights[a] + r.weights[b] - 1) < kOnLine; },
        [&](const PointResult& r) { return r.weights[b]; });
    line.name = csv.gait_names[a] + " -> " + csv.gait_names[b];
    line.request.line = csv.gait_names[a] + ":" + csv.gait_names[b];
    return line;
  };
  std::vector<std::pair<int, int>> pairs;
  std::vector<int> on_lines(static_cast<size_t>(n), 0);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (static_cast<int>(pair_line(a, b).t.size()) < min_line_points) continue;
      pairs.emplace_back(a, b);
      ++on_lines[a], ++on_lines[b];
    }
  }
  for (const auto& [a, b] : pairs) keep(on_lines[b] > on_lines[a] ? pair_line(b, a) : pair_line(a, b));
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      std::set<double> xs, ys;
      std::set<std::pair<double, double>> cells;
      for (const PointResult& r : csv.rows) {
        if (!OthersZero(r, a, b)) continue;
        xs.insert(r.weights[a] + 0.0);
        ys.insert(r.weights[b] + 0.0);
        cells.insert({r.weights[a] + 0.0, r.weights[b] + 0.0});
      }
      if (xs.size() < 3 || ys.size() < 3 || 2 * cells.size() < xs.size() * ys.size()) continue;
      SweepGrid grid;
      grid.name = csv.gait_names[a] + " x " + csv.gait_names[b];
      grid.request.grid = csv.gait_names[a] + "," + csv.gait_names[b];
      grid.a = a;
      grid.b = b;
      grid.points = static_cast<int>(cells.size());
      out.grids.push_back(std::move(grid));
    }
  }
  return out;
}

}  // namespace gaitspace::experiments
