#include "controllers/controller.h"

#include <cmath>
#include <string>

namespace gaitspace::controllers {

bool PdGains::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(omega > 0 && std::isfinite(omega))) return fail("PdGains.omega must be finite and > 0");
  if (!(zeta >= 0 && std::isfinite(zeta))) return fail("PdGains.zeta must be finite and >= 0");
  if (!(inertia_floor >= 0 && std::isfinite(inertia_floor))) return fail("PdGains.inertia_floor must be finite and >= 0");
  return true;
}

void PositionError(const mjModel* m, const double* qpos, const double* qpos_ref, double* err) {
  mj_differentiatePos(m, err, 1.0, qpos, qpos_ref);
}

Eigen::VectorXd InertiaDiagonal(const mjModel* m, const mjData* d) {
  Eigen::VectorXd out(m->nv);
  for (int i = 0; i < m->nv; ++i) out[i] = d->qM[m->dof_Madr[i]];
  return out;
}

void GainsFromInertia(const PdGains& gains, const Eigen::VectorXd& inertia, Eigen::VectorXd* kp, Eigen::VectorXd* kd) {
  const Eigen::VectorXd I = inertia.cwiseMax(gains.inertia_floor);
  *kp = gains.omega * gains.omega * I;
  *kd = 2.0 * gains.zeta * gains.omega * I;
}

}  // namespace gaitspace::controllers
