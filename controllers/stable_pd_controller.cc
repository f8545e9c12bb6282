#include "controllers/stable_pd_controller.h"

namespace gaitspace::controllers {

Status StablePdController::Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) {
  (void)humanoid;
  std::string why;
  if (!gains_.IsValid(&why)) return Error{why};
  if (m->opt.integrator != mjINT_EULER) return Error{"stable PD needs MuJoCo's Euler integrator (implicit damping)"};
  GainsFromInertia(gains_, InertiaDiagonal(m, d), &kp_, &kd_);
  for (int i = 6; i < m->nv; ++i) m->dof_damping[i] += kd_[i] + m->opt.timestep * kp_[i];
  err_.resize(m->nv);
  return {};
}

Status StablePdController::Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference,
                                   ControlOutput* out) {
  PositionError(m, d->qpos, reference.qpos.data(), err_.data());
  out->joint_torque = kp_.cwiseProduct(err_) + kd_.cwiseProduct(reference.qvel);
  out->joint_torque.head(6).setZero();
  out->root_wrench.setZero();
  return {};
}

}  // namespace gaitspace::controllers
