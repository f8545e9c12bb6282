// Tier 1 of DESIGN §4: what the reference alone says about its contact with the floor, read at
// the humanoid's sole points (the bottom corners of its sole boxes; humanoid.h), not at the
// ankle (ankle skate is confounded by style: elderly 0.96 m/m vs normal 0.37, DESIGN §4).
//
// With z_k(t) the height of sole point k above the floor plane at frame t and
// z_min(t) = min_k z_k(t):
//   penetration_m  = max(0, -min_t z_min(t))                 deepest point below the floor
//   float_m        = mean_t z_min(t)                          how high the lowest point floats
//   airborne_frac  = #{t : z_min(t) > band} / #frames         no sole point on the floor
//                    (check.h then counts only the frames where the body does not fall
//                    freely: a run's flight needs no contact force)
//   skate_m_per_m  = mean_k sum_t [z_k(t) <= band and z_k(t-1) <= band] |xy_k(t) - xy_k(t-1)|
//                    / distance walked                         travel on the floor per metre
//                  distance walked = max(|speed|, kMinSkateSpeed_mps) x duration: a blend that
//                  stands or walks backwards (extrapolations do) is judged on the scale of a
//                  slow walk, 0.1 m/s, not divided by zero.
// band = contact_band_m: a point within it of the floor counts as touching.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "gaitspace/physics/humanoid.h"
#include "gaitspace/physics/metrics.h"
#include "gaitspace/physics/reference.h"

namespace gaitspace::physics {

inline constexpr double kMinSkateSpeed_mps = 0.1;

// The distance walked that the slide metrics divide by (skate_m_per_m above, the inverse
// dynamics' id_loaded_slide_m_per_m): max(|speed|, kMinSkateSpeed_mps) x duration.
inline double WalkedDistance(const Reference& reference) {
  return std::max(std::abs(reference.speed_mps), kMinSkateSpeed_mps) * reference.duration_s();
}

struct KinematicOptions {
  double contact_band_m = 0.01;  // in (0, 0.1]
  bool IsValid(std::string* error) const;
};

// World positions of every sole point (left first, as humanoid.soles) at one configuration:
// p_W (3 x num points). `d` is scratch state of the humanoid's model (mj_kinematics runs on it).
void SolePointPositions(const Humanoid& humanoid, const mjModel* m, mjData* d, const double* qpos,
                        Eigen::Matrix3Xd* p_W);

// The four kinematic metrics of the reference. `d`: scratch state of `m`.
// `airborne`, if given, receives (num_frames) flags: no sole point on the floor.
MetricSet KinematicMetrics(const Humanoid& humanoid, const mjModel* m, mjData* d, const Reference& reference,
                           const KinematicOptions& options = {}, std::vector<bool>* airborne = nullptr);

}  // namespace gaitspace::physics
