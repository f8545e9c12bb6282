#include "gaitspace/physics/zero_moment_point.h"

#include <cmath>
#include <vector>

namespace gaitspace::physics {

std::optional<Eigen::Vector2d> DynamicZmp(const mjModel* m, mjData* d, double floor_z, double min_support_fraction) {
  if (m->njnt == 0 || m->jnt_type[0] != mjJNT_FREE) return std::nullopt;
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);
  std::vector<mjtNum> tau(static_cast<size_t>(m->nv));
  mj_rne(m, d, 1, tau.data());
  const int root = m->jnt_bodyid[0], dof = m->jnt_dofadr[0];
  // A free joint's translational dofs are world axes; its rotational ones the root body's own
  // axes, about the joint's anchor.
  const Eigen::Vector3d f(tau[dof], tau[dof + 1], tau[dof + 2]);
  const Eigen::Vector3d n_local(tau[dof + 3], tau[dof + 4], tau[dof + 5]);
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * root);
  const Eigen::Vector3d n = R * n_local;
  const Eigen::Vector3d o = Eigen::Map<const Eigen::Vector3d>(d->xanchor);
  const double weight = mj_getTotalmass(m) * std::abs(m->opt.gravity[2]);
  if (!(f.z() > min_support_fraction * weight) || !n.allFinite()) return std::nullopt;
  const double rz = o.z() - floor_z;
  return Eigen::Vector2d(o.x() - (n.y() + rz * f.x()) / f.z(), o.y() + (n.x() - rz * f.y()) / f.z());
}

std::optional<Eigen::Vector2d> ContactCentreOfPressure(const mjModel* m, const mjData* d) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double total = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (m->geom_bodyid[c.geom1] != 0 && m->geom_bodyid[c.geom2] != 0) continue;  // not with the floor
    mjtNum force[6];
    mj_contactForce(m, d, i, force);
    if (!(force[0] > 0)) continue;  // the normal component, contact frame
    sum += force[0] * Eigen::Vector2d(c.pos[0], c.pos[1]);
    total += force[0];
  }
  if (!(total > 0)) return std::nullopt;
  return sum / total;
}

}  // namespace gaitspace::physics
