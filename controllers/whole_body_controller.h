// The default tracker of DESIGN §4: contact-consistent whole-body tracking.
//
// Per control step, with M, c = qfrc_bias - qfrc_passive at the current state (after mj_step1):
//  1. Desired accelerations on every coordinate, root included:
//       a_des = qacc_ref + K_p e + K_d (v_ref - v),  e = q_ref (-) q (controller.h).
//  2. Contacts: the sole contacts MuJoCo actually has (d->contact between the floor and a sole
//     box; DESIGN §4.1: planning force at near-contacts pushed the pelvis off course) whose
//     point, carried by its foot into the reference pose, lies within release_height_m of the
//     floor there (a contact the reference lifts, e.g. the heel at heel-off, is released: no
//     force and no hold, else the plan pins the heel down forever), each with a 4-edge friction
//     pyramid g_j = n +- mu t_1, n +- mu t_2 (mu = the contact's friction) in its contact frame,
//     so f_k = sum_j x_kj g_j with x >= 0 stays inside the cone and sum x is the normal force.
//  3. One bounded least-squares problem (physics::NnlsSolver) over z = [x >= 0; r free], r the
//     root residual wrench (6). Joint torques are free, so joint rows of the equations of motion
//     M qacc + c = [r; tau] + J_c^T f are satisfied by tau; only the 6 root rows constrain qacc.
//     The accelerations minimise
//       |W^1/2 (qacc - a_des)|^2 + w_c^2 sum_k |J_k qacc + k_c v_k|^2     (contacts held still)
//     with W = diag(max(M_ii, 1 kg m^2)) (DESIGN §4.1: without the floor the optimiser uses head
//     twist and arms as reaction wheels), subject to M_r qacc + c_r = A x + r (A = root rows of
//     J_c^T G). With H = W + w_c^2 J^T J, a_u = H^-1 (W a_des - w_c^2 k_c J^T v_c) its
//     unconstrained minimiser, that is
//       qacc = a_u - P e,  e = b - A x - r,  b = M_r a_u + c_r,  P = H^-1 M_r^T S^-1,
//       S = M_r H^-1 M_r^T,
//     at a cost of e^T S^-1 e over the unconstrained one, so the solve minimises
//       |L^-1 e|^2                                  tracking and contacts (L L^T = S)
//     + rho |L^-1 r|^2                              residual penalty (assist on only)
//     + lambda |z|^2                                uniqueness of the contact forces.
//     The contact rows act on all of qacc, not only through the root: the joints are planned
//     to keep the stance foot still, so MuJoCo's contact solve finds about the planned forces.
//     (The first version put the contact rows after the elimination, where only the
//     6-dimensional root correction P e could satisfy them: the planned stance foot then
//     accelerated into or off the floor as joint PD asked, MuJoCo's actual normal contact force
//     differed from the planned one by 0.27 body weights (mean |difference|, normal_001) and
//     the feet and toes lost 44-61 deg; held in the air, without contacts, it tracked to
//     0.04 deg, so the tracking part was right.)
//     J_k qacc omits the small dJ_k/dt v term (MuJoCo 2.2.2 has no mj_jacDot); k_c damps the
//     sliding MuJoCo's contact solve would otherwise pay for.
//  4. tau = (M qacc + c - J_c^T f) on the joint rows; the root rows equal r.
// Assist on applies r as the root wrench (the minimal residual: contacts pay first, r only for
// what they cannot, rho = 0.01 leaves ~1 % of that gap to tracking). Assist off drops the r
// columns (the plan then stays consistent with what is applied): survival time is the metric.
//
// Step 3 also carries two optional terms, both linear in z since tau is (tau = tau_0 +
// (M P A - G) x + M P r):
//  - effort w_t^2 sum_i (tau_i / L_i)^2 over the joint dofs (L_i: Humanoid torque limits): the
//    contact forces are not unique (many sole corners, 6 root rows); this picks a distribution
//    within the limits. It cannot help when a toe corner is the only contact (normal_001 at
//    t = 0: the toe, limit 21 N m, is asked for 70-100 N m; clamped, toe and foot flop by
//    35-60 deg within 50 ms), the main remaining source of foot error.
//  - hard-ish limits of the ankle and toe dofs (limit_weight w_l > 0): tau_i + s_u = 0.95 L_i,
//    tau_i - s_l = -0.95 L_i with slacks s >= 0 in rows weighted w_l / L_i. Off by default:
//    measured on normal_001 (2.5 s, assist on) it removed toe saturation but raised the mean
//    assist from 0.28 to 0.76 body weights and left the feet at 45-54 deg (the residual then
//    pays for what a toe stance cannot, and the plan leaned on it).
//
// Gains and weights of kHold (WholeBodyOptions::Hold()), measured on the shared clips (2.5 s,
// assist on; notes in the report of this change: tests/controllers/rollout_test.cc Diag.WholeBody
// reproduces them):
//   omega = 10 rad/s, zeta = 1 (K_p = 100 s^-2, K_d = 20 s^-1): the acceleration-level gains of
//     Macchietto et al. 2009 (K_t 20-200, D = 2 sqrt K). Higher gains are not reliably better:
//     results swing with intermittent foot flops rather than with the gain (normal_001 / active_001:
//     omega 10: 11.8 / 11.1 deg, assist 0.28 / 0.58; 15: 21.8 / 6.5 deg, 0.44 / 0.67; 20: falls
//     at 1.0 s / 14.1 deg, 0.26).
//   rho = 0.01 (above): rho = 0.1 normal_001 16.0 deg / 0.23, active_001 23.9 deg / 0.77;
//     rho = 10 fell (1.7 s, 1.3 s): the residual pays for drift, as DESIGN §4.1 found.
//   inertia floor 1 kg m^2 (DESIGN §4.1).
//   w_c = 1 sqrt(kg), k_c = 20 s^-1 (slip decays in 50 ms): on normal_001, w_c = 3 gave
//     11.5 deg but 0.42 body weights of assist (vs 11.8 deg, 0.28), w_c = 30-300 0.38-0.59
//     body weights and 20-70 deg at the feet: stronger holds fight the foot-orientation PD
//     (a foot that lands tilted stays tilted).
//   release_height_m = 0.01 (heel-off): on normal_001 0.005 gave 26.4 deg and 0.57 body weights,
//     0.02 14.2 deg and 0.18, 0.01 11.8 deg and 0.28; active_001 barely moved (11.0-11.3 deg,
//     0.56-0.63). An absolute rule (reference point above the floor, not above that foot's
//     lowest sole point) released every contact of a body that sank a few mm: 14-45 deg.
//   k_c: 0 or 50 s^-1 no better (normal_001 12.6 deg / 0.27; 19.5 deg / 0.51).
//   w_t = 0.1 (0: 12.8 deg on normal_001 vs 11.8; 1: assist 0.43), w_l = 0 (above).
//   lambda = 1e-8 (negligible next to the tracking cost of 1 N of root error, ~1e-2).
//
// ContactLaw::kMuJoCo (issue 14; the default since the swing clearance below). The steps above plan
// with a contact model of their own (hold J qacc = -k_c v, a release rule) that MuJoCo does not
// share: planned and simulated accelerations differ by 20-30 rad/s^2 rms (feet and toes far
// more), so the torques are right for a motion MuJoCo does not produce. kMuJoCo plans with the
// law MuJoCo then applies. For a pyramidal cone each edge e of every contact MuJoCo has (its
// efc rows, no release rule) is one-sided and soft: its force is
//   x_e = max(0, (aref_e - J_e qacc) / R_e),
// with MuJoCo's own efc_aref and efc_R of this step (mj_step1 made them). Per control step one
// bounded least-squares problem over z = [x_A >= 0; qacc free] (A: the edges planned loaded):
//   |W_s^1/2 (qacc - a_des)|^2        tracking (as above; W_s: W with stance legs scaled, below)
// + w_law^2 sum_{e in A} (J_e qacc + R_e x_e - aref_e)^2          MuJoCo's law, loaded edges
// + rho |W_r^-1/2 (M_r qacc + c_r - J_r^T x)|^2                 the root residual r (assist on;
//     assist off: weight root_weight^2, so r ~ 0 and nothing is applied at the root)
// + w_t^2 sum_i (tau_i / L_i)^2,  tau = M qacc + c - J^T x         effort (as above)
// + (100 root_weight / L_i)^2 (tau_i -+ 0.999 L_i)^2, i in C       torque limits the plan reached
// and an active set makes it complementary: every edge starts loaded; an edge solved at x_e = 0
// with J_e qacc > aref_e (separating) leaves A, one outside A with J_e qacc < aref_e (MuJoCo
// would push) returns, a joint whose |tau_i| exceeds its limit L_i joins C; repeat (law_passes;
// law_passes). MuJoCo's forward dynamics with these torques then gives the planned qacc
// (known-answer tests in whole_body_controller_test.cc: 0.05 rad/s^2 rms over 0.5 s of
// normal_001 with the real torque limits, 0.0007 unassisted, against 28 for kHold).
// stance_leg_weight (0.01): a leg whose foot MuJoCo touches tracks its own joint targets at that
// fraction of W (the root and the contact pose it). A soft contact's friction comes only with
// the foot's acceleration along the floor, which joint-space tracking priced above the residual:
// on six shared clips at omega 20, rho 1 the assist went 0.29-0.83 -> 0.13-0.54 bw on the five
// Bandai ones (CMU 0.29 -> 0.40). Gains (omega 20) and rho (law_residual_weight 1) were chosen
// on the same runs; with the swing clearance below, omega 25 and rho 2 (the defaults) were best
// on the 43 shared clips (docs/contact_law.md). With a cheap residual (rho 0.01, as kHold) the
// plan buys contact force and cancels it with assist: tracking the simulator's own unassisted
// 0.8 s of normal_001 then took 1.34 body weights of assist and 14.7 deg (stance legs at full
// weight, omega 10).
// swing_clearance_m (default 0.01): a foot the reference swings (its foot body moving faster
// than 1 m/s) whose lowest simulated sole point k is below the clearance c gets one row
//   w_s J_k,z qacc = w_s (omega^2 (c - z_k) - 2 omega v_k,z)          (w_s = swing_weight)
// (J_k,z the vertical row of the point's Jacobian; dJ/dt v omitted as above). The Bandai
// references' swing toes clear the floor by a few mm and pass up to 4 mm below it; the simulated
// toe caught the floor, that leg (at stance_leg_weight while it touches) went limp and the step
// was lost (normal_001: the toe held at x = 1.1 m while the reference swung it to 1.7 m; the body
// then fell 0.5 m behind). The 43 shared clips at omega 20, rho 1: tracking 9.5 -> 2.5 deg,
// 0.13 -> 0.015 m, assist 0.39 -> 0.16 bw (medians; docs/contact_law.md).
// The 43 shared clips, the knobs tried and dropped, and the distance to issue 14's targets:
// docs/contact_law.md.
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "controllers/controller.h"
#include "gaitspace/physics/nnls.h"

namespace gaitspace::controllers {

inline constexpr double kNoRelease = 1e300;

// How the plan models the floor's contact forces.
enum class ContactLaw {
  kHold,    // the first version's hold J qacc = -k_c v with the release rule (steps 2-3 above; Hold())
  kMuJoCo,  // MuJoCo's own soft-contact law per pyramid edge (below the steps above; the default)
};

struct WholeBodyOptions {
  // Defaults: the law with the gains it tracks the shared clips best at (docs/contact_law.md).
  ContactLaw contact_law = ContactLaw::kMuJoCo;
  double law_weight = 100.0;       // kMuJoCo: weight of the contact-law rows, sqrt(kg), > 0
  double law_residual_weight = 2.0;  // kMuJoCo, assist on: rho of the residual, > 0 (kHold: residual_weight)
  double root_weight = 1000.0;     // kMuJoCo, assist off: weight of the root equations of motion (x100: limits), > 0
  int law_passes = 8;              // kMuJoCo: active-set passes (edges leave or return, limits bind), >= 1
  double stance_leg_weight = 0.01;  // kMuJoCo: tracking weight factor of a leg whose foot MuJoCo touches, in (0, 1]
  double swing_clearance_m = 0.01;  // kMuJoCo: a swinging foot's lowest sole point is lifted to this, m,
                                    // in [0, 0.1] (0: off)
  double swing_weight = 10.0;      // kMuJoCo: weight of the swing clearance rows, sqrt(kg), > 0
  PdGains gains{25.0, 1.0, 0.0};   // acceleration gains: K_p = omega^2, K_d = 2 zeta omega (no inertia scaling)
  // The root's horizontal position (x, y) tracks at its own omega, rad/s (zeta 1), in (0, 100]:
  // at 25 a root 1 cm off asks 6 m/s^2 (0.64 bw) that the feet cannot supply within a step, so
  // the residual pays it; at 7 it asks 0.05 bw. 43 shared clips (2.5 s): assist 0.134 -> 0.088
  // bw, p95 0.27 -> 0.18, 2.55 -> 2.39 deg, 1.5 -> 1.9 cm (docs/contact_law.md).
  double root_xy_omega = 7.0;
  bool assist = true;              // apply the root residual (false: `assist off`)
  double residual_weight = 0.01;   // kHold: rho > 0
  double inertia_floor = 1.0;      // kg m^2 on the tracking weight diag(M), > 0
  double contact_weight = 1.0;     // kHold: w_c >= 0, sqrt(kg)
  double contact_damping = 20.0;   // kHold: k_c >= 0, 1/s
  double regularization = 1e-8;    // lambda >= 0
  double limit_weight = 0.0;       // kHold: w_l >= 0 on the ankle and toe torque limits (0: none, see above)
  // w_t >= 0 on |tau_i / limit_i|; 0 for the law: it fixes each loaded edge's force by qacc, so the
  // effort rows have nothing to choose (six shared clips: the same results to 3 digits, 15 % of the time).
  double torque_weight = 0.0;
  double release_height_m = 0.01;  // kHold: > 0; kNoRelease: plan with every sole contact MuJoCo has
  // Plans every k-th step (>= 1) and applies the same torques and assist in between: 2 plans at
  // 500 Hz under MuJoCo's 1 kHz. On 43 shared takes (2.5 s each) 2 gives the same assist and
  // errors as 1 to two digits (medians 0.090 / 0.18 bw, 2.43 deg, 2.0 cm against 0.088 / 0.18,
  // 2.39, 1.9; all four targets on 24 takes against 25) in 0.67x the time (rollout_bench);
  // 4: about 0.5x, up to 5.4 deg (4.4 at 1); 10: about 0.3x, up to 7.2 deg, targets on 21
  // (docs/contact_law.md).
  int control_stride = 2;
  bool IsValid(std::string* error) const;
  // The first version (kHold) with its own gains: omega 10, torque_weight 0.1, no clearance,
  // a plan every step.
  static WholeBodyOptions Hold();
};

class WholeBodyController : public Controller {
 public:
  explicit WholeBodyController(const WholeBodyOptions& options = {}) : options_(options) {}
  std::string_view name() const override { return options_.assist ? "whole_body" : "whole_body_unassisted"; }
  Status Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) override;
  Status Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference, ControlOutput* out) override;
  // The last solve's active-set passes and the edges it planned with (kMuJoCo).
  int last_passes() const { return passes_; }
  int last_active_edges() const { return active_edges_; }
  // The last solve's report (for tests and the benchmark).
  const physics::NnlsSummary& last_summary() const { return summary_; }
  const Eigen::VectorXd& last_desired_qacc() const { return a_des_; }  // (nv) step 1
  const Eigen::VectorXd& last_planned_qacc() const { return qacc_; }   // (nv) step 3

 private:
  // One plan: the solve of the header's steps.
  Status Plan(const mjModel* m, const mjData* d, const ReferenceSample& reference, ControlOutput* out);

  WholeBodyOptions options_;
  long calls_ = 0;       // Compute calls since Reset
  ControlOutput held_;   // the last plan's output, applied until the next plan (control_stride)
  physics::NnlsSolver solver_;
  physics::NnlsSummary summary_;
  int passes_ = 0, active_edges_ = 0;
  std::vector<char> is_sole_body_;  // (nbody) 0, or 1 + side (0 left, 1 right) of a sole box's body
  std::array<std::vector<physics::SolePoint>, 2> soles_;
  // Workspace (sizes per step).
  physics::MjDataPtr d_ref_;  // the reference's kinematics (contact release)
  double floor_z_ = 0;
  std::vector<int> limited_;                                    // dofs whose limits the plan respects (ankles, toes)
  Eigen::MatrixXd Tx_;                                          // (nv - 6 x 4 k) joint torques per pyramid coefficient
  Eigen::VectorXd limit_inv_;                                   // (nv) 1 / torque limit, 0 on the root
  Eigen::MatrixXd M_, H_;                                       // (nv x nv)
  Eigen::VectorXd err_, a_des_, a_u_, w_inv_, c_, qacc_, tau_;  // (nv)
  Eigen::MatrixXd P_;                                           // (nv x 6)
  Eigen::MatrixXd G_;                                           // (nv x 4 k) generalized forces of the pyramid edges
  Eigen::MatrixXd Jc_;                                          // (3 k x nv)
  Eigen::VectorXd vc_;                                          // (3 k) contact point velocities
  Eigen::MatrixXd A_ls_;                                        // rows x cols of the least-squares problem
  Eigen::VectorXd b_ls_, z_;
  std::vector<Eigen::Matrix<double, 3, 4>> edges_;  // per contact, world
  // kMuJoCo workspace: per constraint row (pyramid edge) of the sole contacts.
  Eigen::MatrixXd Je_;                  // (ne x nv) edge Jacobians
  Eigen::VectorXd R_, aref_, x_, y_;    // (ne) MuJoCo's efc_R, efc_aref; planned force; law residual
  std::vector<char> active_;            // (ne) the edge is planned as loaded
  std::vector<int> act_;                // indices of the active edges
  std::vector<double> track_w_, track_t_;  // (na + nv) the solver's weights and targets: W on qacc, a_des
  std::vector<std::pair<int, double>> clamped_;  // dofs held at a torque limit, and the limit's sign
  std::array<std::vector<int>, 2> leg_dofs_;     // per side, the dofs from the root to the sole bodies
  std::vector<Eigen::Vector3d> edge_dir_;  // (ne) world force direction of the edge on the foot
  std::array<int, 2> foot_body_ = {-1, -1};          // per side, the foot box's body (soles: foot box first)
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jac_;  // (3 x nv) a point's or body's Jacobian
  Eigen::Matrix<double, 2, Eigen::Dynamic> swing_rows_;  // (2 x nv) swing clearance rows, weighted; nswing_ used
  Eigen::Vector2d swing_rhs_ = Eigen::Vector2d::Zero();
  int nswing_ = 0;
  Status ComputeLaw(const mjModel* m, const mjData* d, const ReferenceSample& reference, ControlOutput* out);
};

}  // namespace gaitspace::controllers
