// The default tracker of DESIGN §4: contact-consistent whole-body tracking.
//
// Per control step, with M, c = qfrc_bias - qfrc_passive at the current state (after mj_step1):
//  1. Desired accelerations on every coordinate, root included:
//       a_des = qacc_ref + K_p e + K_d (v_ref - v),  e = q_ref (-) q (controller.h).
//  2. Contacts: the sole contacts MuJoCo actually has (d->contact between the floor and a sole
//     box; DESIGN §4.1: planning force at near-contacts pushed the pelvis off course), each
//     with a 4-edge friction pyramid g_j = n +- mu t_1, n +- mu t_2 (mu = the contact's
//     friction) in its contact frame, so f_k = sum_j x_kj g_j with x >= 0 stays inside the cone
//     and sum x is the normal force.
//  3. One bounded least-squares problem (physics::NnlsSolver) over z = [x >= 0; r free], r the
//     root residual wrench (6). Joint torques are free, so joint rows of the equations of motion
//     M qacc + c = [r; tau] + J_c^T f are satisfied by tau; only the 6 root rows constrain qacc.
//     Among qacc with M_r qacc + c_r = A x + r (A = root rows of J_c^T G), the one nearest a_des
//     in the tracking metric W = diag(max(M_ii, 1 kg m^2)) (DESIGN §4.1: without the floor the
//     optimiser uses head twist and arms as reaction wheels) is
//       qacc = a_des - P e,  e = b - A x - r,  b = M_r a_des + c_r,  P = W^-1 M_r^T S^-1,
//       S = M_r W^-1 M_r^T,
//     with tracking cost |W^1/2 (qacc - a_des)|^2 = e^T S^-1 e. The solve minimises
//       |L^-1 e|^2                                  tracking (L L^T = S)
//     + rho |L^-1 r|^2                              residual penalty (assist on only)
//     + w_c^2 sum_k |J_k qacc + k_c v_k|^2          contacts held still (DESIGN §4.1 joint solve)
//     + lambda |z|^2                                uniqueness of the contact forces,
//     all linear in z because qacc is. J_k qacc omits the small dJ_k/dt v term (MuJoCo 2.2.2 has
//     no mj_jacDot); k_c damps the sliding MuJoCo's contact solve would otherwise pay for.
//  4. tau = (M qacc + c - J_c^T f) on the joint rows; the root rows equal r.
// Assist on applies r as the root wrench (the minimal residual: contacts pay first, r only for
// what they cannot, rho = 0.01 leaves ~1 % of that gap to tracking). Assist off drops the r
// columns (the plan then stays consistent with what is applied): survival time is the metric.
//
// Gains and weights (defaults):
//   omega = 10 rad/s, zeta = 1 (K_p = 100 s^-2, K_d = 20 s^-1): the acceleration-level gains of
//     Macchietto et al. 2009 (K_t 20-200, D = 2 sqrt K); Lee et al. 2010 used K_t = 20, which
//     this tracker measured as too soft for a few-degree tracking error with assist on.
//   rho = 0.01 (above), inertia floor 1 kg m^2 (DESIGN §4.1), w_c = 1 sqrt(kg) (the contact
//     rows weigh like the tracking of a 1 kg body), k_c = 20 s^-1 (slip decays in 50 ms),
//     lambda = 1e-8 (negligible next to the tracking cost of 1 N of root error, ~1e-2).
#pragma once

#include <vector>

#include "controllers/controller.h"
#include "gaitspace/physics/nnls.h"

namespace gaitspace::controllers {

struct WholeBodyOptions {
  PdGains gains{10.0, 1.0, 0.0};    // acceleration gains: K_p = omega^2, K_d = 2 zeta omega (no inertia scaling)
  bool assist = true;               // apply the root residual (false: `assist off`)
  double residual_weight = 0.01;    // rho > 0
  double inertia_floor = 1.0;       // kg m^2 on the tracking weight diag(M), > 0
  double contact_weight = 1.0;      // w_c >= 0, sqrt(kg)
  double contact_damping = 20.0;    // k_c >= 0, 1/s
  double regularization = 1e-8;     // lambda >= 0
  bool IsValid(std::string* error) const;
};

class WholeBodyController : public Controller {
 public:
  explicit WholeBodyController(const WholeBodyOptions& options = {}) : options_(options) {}
  std::string_view name() const override { return options_.assist ? "whole_body" : "whole_body_unassisted"; }
  Status Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) override;
  Status Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference, ControlOutput* out) override;
  // The last solve's report (for tests and the benchmark).
  const physics::NnlsSummary& last_summary() const { return summary_; }

 private:
  WholeBodyOptions options_;
  physics::NnlsSolver solver_;
  physics::NnlsSummary summary_;
  std::vector<char> is_sole_body_;  // (nbody)
  // Workspace (sizes per step).
  Eigen::MatrixXd M_;        // (nv x nv)
  Eigen::VectorXd err_, a_des_, w_inv_, c_, qacc_, tau_;  // (nv)
  Eigen::MatrixXd P_;        // (nv x 6)
  Eigen::MatrixXd G_;        // (nv x 4 k) generalized forces of the pyramid edges
  Eigen::MatrixXd Jc_;       // (3 k x nv)
  Eigen::VectorXd vc_;       // (3 k) contact point velocities
  Eigen::MatrixXd A_ls_;     // rows x cols of the least-squares problem
  Eigen::VectorXd b_ls_, z_;
  std::vector<Eigen::Matrix<double, 3, 4>> edges_;  // per contact, world
};

}  // namespace gaitspace::controllers
