#include "gaitspace/physics/kinematic_metrics.h"

#include <algorithm>
#include <cmath>

namespace gaitspace::physics {

bool KinematicOptions::IsValid(std::string* error) const {
  if (!(contact_band_m > 0 && contact_band_m <= 0.1)) {
    if (error) *error = "contact_band_m must be in (0, 0.1]";
    return false;
  }
  return true;
}

void SolePointPositions(const Humanoid& humanoid, const mjModel* m, mjData* d, const double* qpos,
                        Eigen::Matrix3Xd* p_W) {
  mju_copy(d->qpos, qpos, m->nq);
  mj_kinematics(m, d);
  const long n = static_cast<long>(humanoid.soles[0].size() + humanoid.soles[1].size());
  p_W->resize(3, n);
  long k = 0;
  for (const std::vector<SolePoint>& sole : humanoid.soles) {
    for (const SolePoint& s : sole) {
      p_W->col(k++) = SolePointInWorld(d, s);
    }
  }
}

MetricSet KinematicMetrics(const Humanoid& humanoid, const mjModel* m, mjData* d, const Reference& reference,
                           const KinematicOptions& options, std::vector<bool>* airborne_frames) {
  if (airborne_frames) airborne_frames->assign(static_cast<size_t>(reference.num_frames), false);
  const double band = options.contact_band_m;
  Eigen::Matrix3Xd p, previous;
  double deepest = 0, z_min_sum = 0, travel = 0;
  int airborne = 0;
  for (int t = 0; t < reference.num_frames; ++t) {
    SolePointPositions(humanoid, m, d, reference.qpos.col(t).data(), &p);
    p.row(2).array() -= humanoid.floor_height_m;
    const double z_min = p.row(2).minCoeff();
    deepest = std::max(deepest, -z_min);
    z_min_sum += z_min;
    if (z_min > band) {
      ++airborne;
      if (airborne_frames) (*airborne_frames)[static_cast<size_t>(t)] = true;
    }
    if (t > 0) {
      for (Eigen::Index k = 0; k < p.cols(); ++k) {
        if (p(2, k) <= band && previous(2, k) <= band) travel += (p.col(k).head<2>() - previous.col(k).head<2>()).norm();
      }
    }
    previous = p;
  }
  const double frames = std::max(1, reference.num_frames);
  const double walked = WalkedDistance(reference);
  MetricSet out;
  out.Set("penetration_m", deepest);
  out.Set("float_m", z_min_sum / frames);
  out.Set("airborne_frac", airborne / frames);
  out.Set("skate_m_per_m", walked > 0 ? travel / static_cast<double>(std::max<Eigen::Index>(1, p.cols())) / walked
                                      : std::nan(""));
  return out;
}

}  // namespace gaitspace::physics
