// The forward-simulation metrics of DESIGN §4 tier 3 (names and units: physics/metrics.h) and
// the entry point that runs one controller through a reference.
//
// Over the steps s of a rollout (rollout.h) until the end, a fall or an instability, with
// m = total mass, g = |gravity|, h = timestep, T = steps x h, F_s / T_s the root assist force /
// torque of step s (controller.h), tau_s,i the applied torque of joint dof i (after clamping,
// stable PD's damping force included), L_i its limit:
//   fell                         1 if the rollout detected a fall, else 0
//   fall_time_s                  time of the fall, or T if it did not fall
//   assist_force_mean_bw         mean_s |F_s| / (m g)
//   assist_force_p95_bw          95th percentile over s of |F_s| / (m g) (linear interpolation)
//   assist_torque_rms_nm_per_kg  sqrt(mean_s |T_s|^2) / m
//   foot_slip_m_per_m            mean over sole points k of sum_s [z_k(s) <= band and
//                                z_k(s-1) <= band] |xy_k(s) - xy_k(s-1)|, / (reference speed x T)
//                                (the kinematic skate_m_per_m, on the simulated soles)
//   torque_rms_nm_per_kg         sqrt(mean over s and joint dofs of tau_s,i^2) / m
//   torque_peak_ratio            max over s and joint dofs of |tau_s,i| / L_i (<= 1 up to stable
//                                PD's implicit damping, rollout.h)
//   saturation_frac              clamped (s, i) samples / (steps x joint dofs)
//   tracking_error_deg           rms over tracking samples (every tracking_stride steps) and
//                                rotating joints of the rotation error angle: |e| of a ball
//                                joint's rotation vector, |e_i| of each hinge (root excluded)
//   tracking_error_m             rms over tracking samples and bodies of |x_body - x_body,ref|
//                                (world, root included)
//   cost_of_transport            sum_s h sum_i max(0, tau_s,i v_s,i) / (m g d), d = the root's
//                                horizontal travel start to end, floored at 0.01 m
// A rollout of zero steps gives zeros (fell = 0, fall_time_s = 0).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "controllers/balance_feedback_controller.h"
#include "controllers/controller_registry.h"
#include "controllers/pd_controller.h"
#include "controllers/stable_pd_controller.h"
#include "controllers/root_assist_controller.h"
#include "controllers/rollout.h"
#include "controllers/whole_body_controller.h"
#include "gaitspace/base/expected.h"
#include "gaitspace/physics/humanoid.h"
#include "gaitspace/physics/metrics.h"
#include "gaitspace/physics/reference.h"

namespace gaitspace::controllers {

// Accumulates the formulas above; the rollout feeds it between mj_step1 and mj_step2.
class ForwardMetricsAccumulator {
 public:
  ForwardMetricsAccumulator(const physics::Humanoid& humanoid, const mjModel* m, double contact_band_m);
  // One step at the state of `d` (positions and velocities current): applied joint torques tau
  // (nv, root rows ignored), the root wrench, the clamped dofs of the step.
  void AddStep(const mjData* d, const Eigen::VectorXd& tau, const Eigen::Matrix<double, 6, 1>& root_wrench,
               int saturated);
  // One tracking sample: `d` and `d_ref` (the reference's qpos) both after kinematics.
  void AddTracking(const mjData* d, const mjData* d_ref);
  physics::MetricSet Finish(bool fell, double simulated_s, double reference_speed_mps) const;

 private:
  const physics::Humanoid& humanoid_;
  const mjModel* m_;
  double weight_ = 0;
  std::vector<double> assist_force_bw_;
  double assist_torque_sq_ = 0;
  double tau_sq_ = 0, peak_ratio_ = 0, positive_work_ = 0;
  long tau_samples_ = 0, saturated_ = 0;
  long steps_ = 0;
  double angle_sq_ = 0, pos_sq_ = 0;
  long angle_n_ = 0, pos_n_ = 0;
  Eigen::Matrix3Xd sole_prev_;       // (3 x sole points)
  Eigen::VectorXd slip_;             // (sole points) travel in contact so far (band applied in AddStep)
  double band_;
  Eigen::Vector2d root_start_ = Eigen::Vector2d::Zero(), root_last_ = Eigen::Vector2d::Zero();
  Eigen::VectorXd err_;              // (nv)
};

struct ForwardOptions {
  std::string controller{kDefaultController};  // a name of controller_registry.h
  bool assist = true;           // whole body: apply the root residual (overrides whole_body.assist)
  WholeBodyOptions whole_body;  // gains of the default controller (also balance_feedback's tracker)
  BalanceFeedbackOptions balance;  // balance_feedback (its tracker is whole_body above)
  PdGains pd;                   // joint gains of pd, stable_pd
  RootAssistOptions root_assist;  // root_assist, root_torque_assist (its `force` is set by the kind)
  RolloutOptions rollout;
  bool IsValid(std::string* error) const;
};

using ForwardResult = RolloutResult;

// Runs the chosen controller through `reference` on the humanoid's model `m` (from
// physics::LoadModel(humanoid)) and returns the tier-3 metrics, the instabilities (MuJoCo
// warnings, non-finite states: never a crash; a caller passes them to physics::Judge) and the
// trace if asked. Errors: as Rollout (invalid options, mismatched model or reference).
Expected<ForwardResult> RunForward(const physics::Humanoid& humanoid, const mjModel* m,
                                   const physics::Reference& reference, const ForwardOptions& options = {});

}  // namespace gaitspace::controllers
