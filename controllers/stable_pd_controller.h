// Stable PD (Tan, Liu & Turk 2011, "Stable proportional-derivative controllers"): the PD force
// is evaluated at the next step's state, tau = -K_p (q + h v_{n+1} - q_ref) - K_d (v_{n+1} - v_ref),
// so large gains stay stable at large timesteps.
//
// Implementation: the terms in v_{n+1} are joint damping D = K_d + h K_p written into the
// rollout's copy of the model (dof_damping), which MuJoCo's Euler integrator treats implicitly
// *with* the contact forces of the same step; the explicit remainder is
// tau = K_p e + K_d v_ref (e = q_ref (-) q). DESIGN §4 pitfall: a stable PD that predicts
// v_{n+1} without contact takes the light stance foot as free and cancels the ankle torque (the
// foot flops); MuJoCo's implicit damping inside the constrained solve does not.
// The rollout counts the damping force -D v as controller torque (against the limits too).
// Default gains: as PdController (pd_controller.h); stable PD also tolerates much higher omega.
#pragma once

#include "controllers/controller.h"

namespace gaitspace::controllers {

class StablePdController : public Controller {
 public:
  explicit StablePdController(const PdGains& gains = {}) : gains_(gains) {}
  std::string_view name() const override { return "stable_pd"; }
  Status Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) override;
  Status Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference, ControlOutput* out) override;

 private:
  PdGains gains_;
  Eigen::VectorXd kp_, kd_, err_;  // (nv)
};

}  // namespace gaitspace::controllers
