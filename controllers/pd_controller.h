// Explicit PD tracking (DESIGN §4 baseline): tau_i = K_p,i e_i + K_d,i (v_ref,i - v_i) on every
// joint dof, e = q_ref (-) q (controller.h), root unactuated and unassisted.
//
// Default gains (controller.h PdGains): omega = 15 rad/s, zeta = 1: a rise time of ~0.1 s, well
// inside a step (~0.5 s), and omega h = 0.015 at h = 1 ms, far inside the explicit-Euler
// stability bound (omega h < 2 with the damping). DESIGN §4 measured that plain PD of this kind
// cannot keep the humanoid walking (falls after 1.1-2.3 s): it is a baseline, not a verdict.
#pragma once

#include <string>

#include "controllers/controller.h"

namespace gaitspace::controllers {

class PdController : public Controller {
 public:
  explicit PdController(const PdGains& gains = {}) : gains_(gains) {}
  std::string_view name() const override { return "pd"; }
  Status Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) override;
  Status Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference, ControlOutput* out) override;

  const Eigen::VectorXd& kp() const { return kp_; }  // (nv) N m/rad (root rows unused)
  const Eigen::VectorXd& kd() const { return kd_; }  // (nv) N m s/rad

 private:
  PdGains gains_;
  Eigen::VectorXd kp_, kd_, err_;  // (nv)
};

}  // namespace gaitspace::controllers
