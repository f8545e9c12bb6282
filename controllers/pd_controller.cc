#include "controllers/pd_controller.h"

namespace gaitspace::controllers {

Status PdController::Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) {
  (void)humanoid;
  std::string why;
  if (!gains_.IsValid(&why)) return Error{why};
  GainsFromInertia(gains_, InertiaDiagonal(m, d), &kp_, &kd_);
  err_.resize(m->nv);
  return {};
}

Status PdController::Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference, ControlOutput* out) {
  PositionError(m, d->qpos, reference.qpos.data(), err_.data());
  const Eigen::Map<const Eigen::VectorXd> v(d->qvel, m->nv);
  out->joint_torque = kp_.cwiseProduct(err_) + kd_.cwiseProduct(reference.qvel - v);
  out->joint_torque.head(6).setZero();
  out->root_wrench.setZero();
  return {};
}

}  // namespace gaitspace::controllers
