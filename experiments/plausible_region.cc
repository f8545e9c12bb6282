#include "experiments/plausible_region.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

namespace gaitspace::experiments {

namespace {

constexpr double kEps = 1e-9;

}  // namespace

Expected<RegionReport> AnalyseGridRegion(const ResultsCsvContents& csv, int a, int b) {
  std::vector<double> xs, ys;
  std::map<std::pair<double, double>, bool> plausible;
  for (const PointResult& row : csv.rows) {
    bool on = true;
    for (size_t g = 0; g < row.weights.size(); ++g) {
      if (static_cast<int>(g) != a && static_cast<int>(g) != b && row.weights[g] != 0) on = false;
    }
    if (!on) continue;
    const double x = row.weights[a], y = row.weights[b];
    plausible.emplace(std::make_pair(x, y), row.plausible());
    xs.push_back(x);
    ys.push_back(y);
  }
  if (plausible.empty()) return Error{"no row lies on the grid"};
  for (std::vector<double>* v : {&xs, &ys}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  const int nx = static_cast<int>(xs.size()), ny = static_cast<int>(ys.size());
  std::vector<int> region(static_cast<size_t>(nx * ny), -1);  // (ny x nx): region of a plausible cell
  auto ok = [&](int ix, int iy) {
    const auto it = plausible.find({xs[ix], ys[iy]});
    return it != plausible.end() && it->second;
  };
  RegionReport r;
  r.cells = static_cast<int>(plausible.size());
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      if (!ok(ix, iy) || region[iy * nx + ix] >= 0) continue;
      int size = 0;
      std::vector<std::pair<int, int>> stack = {{ix, iy}};
      region[iy * nx + ix] = r.regions;
      while (!stack.empty()) {
        const auto [cx, cy] = stack.back();
        stack.pop_back();
        ++size;
        for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const int x = cx + dx, y = cy + dy;
          if (x < 0 || y < 0 || x >= nx || y >= ny || !ok(x, y) || region[y * nx + x] >= 0) continue;
          region[y * nx + x] = r.regions;
          stack.push_back({x, y});
        }
      }
      r.plausible += size;
      r.region_sizes.push_back(size);
      ++r.regions;
    }
  }
  std::sort(r.region_sizes.rbegin(), r.region_sizes.rend());
  auto check = [&](const std::function<bool(double, double)>& inside) {
    HullCheck h;
    int first = -2;
    bool one = true;
    for (int iy = 0; iy < ny; ++iy) {
      for (int ix = 0; ix < nx; ++ix) {
        if (!inside(xs[ix], ys[iy])) continue;
        ++h.points;
        const int reg = ok(ix, iy) ? region[iy * nx + ix] : -1;
        if (reg >= 0) ++h.plausible;
        if (reg < 0 || (first != -2 && reg != first)) one = false;
        if (first == -2) first = reg;
      }
    }
    h.in_one_region = one && h.points > 0;
    return h;
  };
  r.segment = check([](double s, double t) { return std::abs(s + t - 1) <= kEps && s >= -kEps && t >= -kEps; });
  r.triangle = check([](double s, double t) { return s >= -kEps && t >= -kEps && s + t <= 1 + kEps; });
  return r;
}

}  // namespace gaitspace::experiments
