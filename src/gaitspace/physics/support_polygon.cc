#include "gaitspace/physics/support_polygon.h"

#include <algorithm>

namespace gaitspace::physics {

namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

}  // namespace

std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {  // lower hull
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i > 0; --i) {  // upper hull
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k - 1);  // the last point repeats the first
  return hull;
}

std::vector<Eigen::Vector2d> SupportPolygon(const physics::Humanoid& humanoid, const mjData* d, double band_m) {
  std::vector<Eigen::Vector2d> points;
  for (const std::vector<physics::SolePoint>& sole : humanoid.soles) {
    for (const physics::SolePoint& s : sole) {
      const Eigen::Vector3d p = physics::SolePointInWorld(d, s);
      if (p.z() - humanoid.floor_height_m <= band_m) points.push_back(p.head<2>());
    }
  }
  return ConvexHull(std::move(points));
}

}  // namespace gaitspace::physics
