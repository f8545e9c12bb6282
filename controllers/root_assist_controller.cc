#include "controllers/root_assist_controller.h"

#include <cmath>

namespace gaitspace::controllers {

bool RootAssistOptions::IsValid(std::string* error) const {
  if (!joints.IsValid(error)) return false;
  if (!(force_kp >= 0 && std::isfinite(force_kp) && torque_kp >= 0 && std::isfinite(torque_kp) && damping_ratio >= 0 &&
        std::isfinite(damping_ratio))) {
    if (error != nullptr) *error = "RootAssistOptions: gains must be finite and >= 0";
    return false;
  }
  return true;
}

Status RootAssistController::Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) {
  std::string why;
  if (!options_.IsValid(&why)) return Error{why};
  if (Status st = joints_.Reset(humanoid, m, d); !st) return st;
  const Eigen::VectorXd I = InertiaDiagonal(m, d);
  for (int i = 0; i < 6; ++i) {
    const double k = i < 3 ? (options_.force ? options_.force_kp : 0.0) : options_.torque_kp;
    kp_[i] = k;
    kd_[i] = 2.0 * options_.damping_ratio * std::sqrt(k * I[i]);
  }
  err_.resize(m->nv);
  return {};
}

Status RootAssistController::Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference,
                                     ControlOutput* out) {
  if (Status st = joints_.Compute(m, d, reference, out); !st) return st;
  mj_differentiatePos(m, err_.data(), 1.0, d->qpos, reference.qpos.data());
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> v(d->qvel);
  out->root_wrench = kp_.cwiseProduct(err_.head<6>()) + kd_.cwiseProduct(reference.qvel.head<6>() - v);
  return {};
}

}  // namespace gaitspace::controllers
