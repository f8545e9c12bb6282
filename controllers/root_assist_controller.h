// PD root assist (DESIGN §4 baseline): explicit joint PD (pd_controller.h) plus a PD wrench on
// the root that pulls it to the reference root pose, F = K_f e_p + D_f (v_ref - v) (world) and
// T = K_t e_r + D_t (w_ref - w) (root frame), e = q_ref (-) q on the free joint (controller.h).
//
// Default gains, from DESIGN §4.1 (prototype on the shared clips): a torque-only orientation
// assist of 500 N m/rad kept the humanoid walking whole clips in 5 of 7 runs; a force-only assist
// needed 8000 N/m. Damping critically damps each: D = 2 sqrt(K I), I = total mass for the force,
// the root's rotational diagonal of M (whole-body inertia about the root) for the torque.
// DESIGN §4 measured that this assist pays for the controller's drift (0.6-0.9 body weights on
// real walks): it keeps the body up, it does not judge the motion.
#pragma once

#include "controllers/controller.h"
#include "controllers/pd_controller.h"

namespace gaitspace::controllers {

struct RootAssistOptions {
  PdGains joints;
  bool force = true;             // false: torque-only assist
  double force_kp = 8000.0;      // N/m, >= 0
  double torque_kp = 500.0;      // N m/rad, >= 0
  double damping_ratio = 1.0;    // >= 0
  bool IsValid(std::string* error) const;
};

class RootAssistController : public Controller {
 public:
  explicit RootAssistController(const RootAssistOptions& options = {}) : options_(options), joints_(options.joints) {}
  std::string_view name() const override { return options_.force ? "pd_root_assist" : "pd_root_torque_assist"; }
  Status Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) override;
  Status Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference, ControlOutput* out) override;

 private:
  RootAssistOptions options_;
  PdController joints_;
  Eigen::Matrix<double, 6, 1> kp_, kd_;
  Eigen::VectorXd err_;  // (nv)
};

}  // namespace gaitspace::controllers
