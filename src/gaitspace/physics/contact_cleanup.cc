#include "gaitspace/physics/contact_cleanup.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace gaitspace::physics {

namespace {

constexpr double kHysteresis = 1.5;      // a started phase continues up to 1.5x the thresholds
constexpr double kRotationScale_m = 0.1;  // m/rad: weight of the rotation error in the IK
constexpr double kMaxStep_m = 0.02;       // IK error clamp per iteration
constexpr double kMaxStep_rad = 0.1;
constexpr double kContactSoftness_m = 0.005;  // soft-min length of the contact point's height
constexpr double kReachMargin_m = 0.01;  // a corrected leg stays this much short of straight
constexpr double kReachSoftness_m = 0.003;  // how softly the room to lengthen a leg reaches 0
constexpr double kRootDropSigma_s = 0.04;  // smoothing of the root drop envelope
constexpr double kRefreshSlack_m = 1e-6;  // error growth that refreshes the IK Jacobian
constexpr double kSolveTolerance = 1e-8;  // rad: IK step norm at convergence (header)
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

using RowJac = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;

Eigen::Matrix3d BodyRotation(const mjData* d, int body) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
}
Eigen::Vector3d BodyPosition(const mjData* d, int body) { return Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body); }

// Rotation vector of R (world frame when R = R_goal R_cur^T).
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// 6s^5 - 15s^4 + 10s^3 on [0, 1]: zero first and second derivatives at both ends.
// How much harder a ball-joint knee is held to the input off its flexion axis.
constexpr double kKneeOffAxisWeight = 100.0;

double SmootherStep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (s * (6.0 * s - 15.0) + 10.0);
}

struct Foot {
  int body = -1;                 // MuJoCo body of the foot segment (the ankle joint's)
  std::vector<int> leg_dofs;     // hip .. ankle dofs (the IK's columns)
  std::vector<int> leg_joints;   // skeleton joints of those dofs
  int toe_joint = -1;            // skeleton joint, -1 if none or not simulated
  int hip_body = -1;             // MuJoCo body of the chain's top joint
  double length_m = 0;           // hip to ankle, straight
  std::vector<bool> qpos_mask;   // (nq): qpos of the IK's joints (hip .. ankle)
  // The knee's regularisation when it is a ball joint: its dofs (first of three in leg_dofs,
  // -1 if none) and the weight matrix mu a a^T + mu_off (I - a a^T), a the axis the input's
  // knee turns about most (its flexion).
  int knee_column = -1;
  Eigen::Matrix3d knee_weight = Eigen::Matrix3d::Zero();
};


// mj_differentiatePos and mj_integratePos on one leg's joints only (they walk every joint of
// the body, and ran for every IK iteration: most of its cost after mj_kinematics). `v`: (the
// leg's dofs, leg_dofs order); b - a, and q moved by v.
void LegDifference(const Humanoid& humanoid, const std::vector<int>& leg_joints, const double* qa, const double* qb,
                   Eigen::VectorXd* v) {
  int c = 0;
  for (int j : leg_joints) {
    const HumanoidJoint& hj = humanoid.joints[static_cast<size_t>(j)];
    const int a = hj.qpos_address;
    if (hj.kind == JointKind::kBall) {
      mju_subQuat(v->data() + c, qb + a, qa + a);  // qa * quat(v) = qb
    } else {
      for (int k = 0; k < hj.num_dofs; ++k) (*v)[c + k] = qb[a + k] - qa[a + k];
    }
    c += hj.num_dofs;
  }
}
void LegIntegrate(const Humanoid& humanoid, const std::vector<int>& leg_joints, const Eigen::VectorXd& v, double* q) {
  int c = 0;
  for (int j : leg_joints) {
    const HumanoidJoint& hj = humanoid.joints[static_cast<size_t>(j)];
    const int a = hj.qpos_address;
    if (hj.kind == JointKind::kBall) {
      mju_quatIntegrate(q + a, v.data() + c, 1.0);
    } else {
      for (int k = 0; k < hj.num_dofs; ++k) q[a + k] += v[c + k];
    }
    c += hj.num_dofs;
  }
}

void AppendJointDofs(const HumanoidJoint& hj, std::vector<int>* dofs) {
  for (int k = 0; k < hj.num_dofs; ++k) dofs->push_back(hj.dof_address + k);
}

void MarkQpos(const HumanoidJoint& hj, std::vector<bool>* mask) {
  const int nq = hj.kind == JointKind::kBall ? 4 : hj.num_dofs;
  for (int k = 0; k < nq; ++k) (*mask)[static_cast<size_t>(hj.qpos_address + k)] = true;
}

bool HasDofs(const HumanoidJoint& hj) {
  return (hj.kind == JointKind::kBall || hj.kind == JointKind::kHinge) && hj.num_dofs > 0;
}

// Runs of true, closed over gaps shorter than min_gap frames, then runs shorter than min_len
// frames dropped.
std::vector<std::pair<int, int>> Runs(const std::vector<bool>& on, int min_gap, int min_len) {
  std::vector<std::pair<int, int>> runs;
  const int n = static_cast<int>(on.size());
  for (int t = 0; t < n;) {
    if (!on[static_cast<size_t>(t)]) {
      ++t;
      continue;
    }
    int e = t;
    while (e + 1 < n && on[static_cast<size_t>(e + 1)]) ++e;
    if (!runs.empty() && t - runs.back().second - 1 < min_gap) {
      runs.back().second = e;
    } else {
      runs.emplace_back(t, e);
    }
    t = e + 1;
  }
  std::vector<std::pair<int, int>> out;
  for (const auto& r : runs) {
    if (r.second - r.first + 1 >= min_len) out.push_back(r);
  }
  return out;
}

}  // namespace

bool ContactCleanupOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(contact_height_m > 0 && contact_height_m <= 0.2)) return fail("contact_height_m must be in (0, 0.2]");
  if (!(contact_speed_mps > 0 && contact_speed_mps <= 5)) return fail("contact_speed_mps must be in (0, 5]");
  if (!(min_stance_s >= 0 && min_stance_s <= 2)) return fail("min_stance_s must be in [0, 2]");
  if (!(min_gap_s >= 0 && min_gap_s <= 1)) return fail("min_gap_s must be in [0, 1]");
  if (!(blend_s >= 0 && blend_s <= 1)) return fail("blend_s must be in [0, 1]");
  if (ik_iterations < 1 || ik_iterations > 1000) return fail("ik_iterations must be in [1, 1000]");
  if (!(ik_damping > 0 && ik_damping <= 1)) return fail("ik_damping must be in (0, 1]");
  if (!(ik_position_tolerance_m > 0 && ik_position_tolerance_m <= 0.1)) {
    return fail("ik_position_tolerance_m must be in (0, 0.1]");
  }
  if (!(max_unheld_m >= 0 && max_unheld_m <= 0.5)) return fail("max_unheld_m must be in [0, 0.5]");
  if (!(max_root_drop_m >= 0 && max_root_drop_m <= 0.2)) return fail("max_root_drop_m must be in [0, 0.2]");
  if (!(ik_orientation_tolerance_deg > 0 && ik_orientation_tolerance_deg <= 45)) {
    return fail("ik_orientation_tolerance_deg must be in (0, 45]");
  }
  return true;
}

std::string ContactCleanupSummary::BriefReport() const {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "stance phases L %d R %d, %d frames corrected, correction max %.4f m mean %.4f m, joint change max "
                "%.2f deg, IK %s (%d unconverged, worst %.4f m %.2f deg), reach-limited %d (worst %.4f m short), root lowered up to %.4f m",
                stance_phases[0], stance_phases[1], corrected_frames, max_correction_m, mean_correction_m,
                max_joint_change_deg, ik_converged ? "converged" : "NOT converged", ik_unconverged_frames,
                max_ik_position_error_m, max_ik_orientation_error_deg, reach_limited_frames, max_reach_shortfall_m, max_root_drop_m);
  return buf;
}

namespace {

// One clean-up: the numbered phases of the header as methods, sharing the state below. Arrays
// indexed [s] are per foot (0 left, 1 right), then per reference frame (n).
class CleanupRun {
 public:
  CleanupRun(const Humanoid& humanoid, const mjModel* m, const Reference& in, const ContactCleanupOptions& options)
      : humanoid(humanoid), m(m), in(in), options(options), n(in.num_frames), nq(m->nq), nv(m->nv), dt(in.dt_s),
        floor_z(humanoid.floor_height_m) {}

  Expected<Reference> Run(ContactCleanupSummary* summary) {
    if (Status st = Legs(); !st) return Error{st.error()};
    d.reset(mj_makeData(m));
    if (!d) return Error{"cannot allocate MuJoCo data"};
    MeasureInput();
    FindStances();
    PlanCorrections();
    PlanRootDrop();
    return Solve(summary);
  }

 private:
  // The two legs: their chains, dofs, lengths and knees.
  Status Legs() {
    // The two legs.
    for (int s = 0; s < 2; ++s) {
      Foot& f = feet[static_cast<size_t>(s)];
      const FootChain& chain = humanoid.topology.feet[static_cast<size_t>(s)];
      if (chain.ankle < 0 || humanoid.soles[static_cast<size_t>(s)].size() < 4) {
        return Error{std::string(s == 0 ? "left" : "right") + " foot has no sole points"};
      }
      const HumanoidJoint& ankle = humanoid.joints[static_cast<size_t>(chain.ankle)];
      if (ankle.body_id < 0) return Error{"a foot has no body"};
      f.body = ankle.body_id;
      f.qpos_mask.assign(static_cast<size_t>(nq), false);
      for (int j = chain.ankle; j >= 0 && j != humanoid.topology.pelvis; j = humanoid.skeleton.joint(j).parent) {
        const HumanoidJoint& hj = humanoid.joints[static_cast<size_t>(j)];
        if (hj.kind == JointKind::kFree) return Error{"a leg chain reaches the free root"};
        if (!HasDofs(hj)) continue;
        AppendJointDofs(hj, &f.leg_dofs);
        f.leg_joints.push_back(j);
        MarkQpos(hj, &f.qpos_mask);
      }
      if (f.leg_dofs.size() < 6) return Error{"a leg has fewer than 6 dofs to place its foot"};
      // The hip (top of the chain) and the leg's length when straight: its bones below the hip.
      f.hip_body = humanoid.joints[static_cast<size_t>(f.leg_joints.back())].body_id;
      for (size_t i = 0; i + 1 < f.leg_joints.size(); ++i) {
        f.length_m += humanoid.joints[static_cast<size_t>(f.leg_joints[i])].translation.norm();
      }
      if (chain.toe >= 0 && HasDofs(humanoid.joints[static_cast<size_t>(chain.toe)])) {
        f.toe_joint = chain.toe;
      }
      // A ball-joint knee (BVH knees have three channels) lets the IK reach a plant by twisting
      // and splaying the knee instead of flexing it; with the weak regularisation that suits the
      // hip and ankle, the solution drifts along those directions until it snaps back (a knee
      // from 18 to 51 deg in 8 ms: 200 bw of residual). Off the knee's own flexion axis (the
      // principal axis of the input's knee angular velocity) it is held kKneeOffAxisWeight
      // times harder.
      if (f.leg_joints.size() >= 3) {
        const HumanoidJoint& knee = humanoid.joints[static_cast<size_t>(f.leg_joints[1])];
        if (knee.kind == JointKind::kBall && knee.num_dofs == 3) {
          Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
          for (int t = 0; t < n; ++t) {
            const Eigen::Vector3d w = in.qvel.block<3, 1>(knee.dof_address, t);
            C += w * w.transpose();
          }
          const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
          const Eigen::Vector3d a = eig.eigenvectors().col(2);
          const double mu = options.ik_damping * options.ik_damping;
          f.knee_weight = mu * a * a.transpose() + kKneeOffAxisWeight * mu * (Eigen::Matrix3d::Identity() - a * a.transpose());
          for (size_t c = 0; c < f.leg_dofs.size(); ++c) {
            if (f.leg_dofs[c] == knee.dof_address) f.knee_column = static_cast<int>(c);
          }
        }
      }
    }
    return Status::Ok();
  }

  void MeasureInput() {
    // 1. Per frame: the input foot poses, lowest sole point and sole centroid per foot.
    sole_at.resize(static_cast<size_t>(n));
    for (int s = 0; s < 2; ++s) {
      p_in[static_cast<size_t>(s)].resize(static_cast<size_t>(n));
      hip[static_cast<size_t>(s)].resize(static_cast<size_t>(n));
      centroid[static_cast<size_t>(s)].resize(static_cast<size_t>(n));
      R_in[static_cast<size_t>(s)].resize(static_cast<size_t>(n));
      z_low[static_cast<size_t>(s)].resize(static_cast<size_t>(n));
    }
    auto sole_world = [&](const SolePoint& sp) {
      return Eigen::Vector3d(BodyPosition(d.get(), sp.body_id) + BodyRotation(d.get(), sp.body_id) * sp.p_BP);
    };
    for (int t = 0; t < n; ++t) {
      mju_copy(d->qpos, in.qpos.col(t).data(), nq);
      mj_kinematics(m, d.get());
      for (size_t s = 0; s < 2; ++s) {
        p_in[s][static_cast<size_t>(t)] = BodyPosition(d.get(), feet[s].body);
        hip[s][static_cast<size_t>(t)] = BodyPosition(d.get(), feet[s].hip_body);
        R_in[s][static_cast<size_t>(t)] = Eigen::Quaterniond(BodyRotation(d.get(), feet[s].body));
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        double low = std::numeric_limits<double>::infinity();
        if (s == 0) sole_at[static_cast<size_t>(t)].resize(3, static_cast<Eigen::Index>(humanoid.soles[0].size() + humanoid.soles[1].size()));
        Eigen::Index col = s == 0 ? 0 : static_cast<Eigen::Index>(humanoid.soles[0].size());
        for (const SolePoint& sp : humanoid.soles[s]) {
          const Eigen::Vector3d p = sole_world(sp);
          sole_at[static_cast<size_t>(t)].col(col++) = p;
          c += p;
          low = std::min(low, p.z() - floor_z);
        }
        centroid[s][static_cast<size_t>(t)] = c / static_cast<double>(humanoid.soles[s].size());
        z_low[s][static_cast<size_t>(t)] = low;
      }
    }

    // The foot's turn about the vertical from frame t to t + 1: the vertical component of the
    // rotation vector of R_{t+1} R_t^T (its yaw rate; pitch about a horizontal axis, the roll from
    // heel to toe, does not count).
    for (size_t s = 0; s < 2; ++s) {
      yaw_step[s].assign(static_cast<size_t>(n), 0.0);
      for (int t = 0; t + 1 < n; ++t) {
        const Eigen::Matrix3d dR = R_in[s][static_cast<size_t>(t + 1)].toRotationMatrix() *
                                   R_in[s][static_cast<size_t>(t)].toRotationMatrix().transpose();
        yaw_step[s][static_cast<size_t>(t)] = RotationVector(dR).z();
      }
    }
  }

  void FindStances() {
    // 2. Stance phases, per foot.
    const int min_gap = static_cast<int>(std::lround(options.min_gap_s / dt));
    const int min_len = std::max(1, static_cast<int>(std::lround(options.min_stance_s / dt)));
    const int ramp = std::max(1, static_cast<int>(std::lround(options.blend_s / dt)));
    // hold[s][t]: how much of foot s's contact slip is removed at frame t (1 in the core of a
    // stance phase, smoothly 0 at its first and last frames).
    for (size_t s = 0; s < 2; ++s) {
      std::vector<bool> on(static_cast<size_t>(n), false);
      bool in_phase = false;
      for (int t = 0; t < n; ++t) {
        const int a = std::max(0, t - 1), b = std::min(n - 1, t + 1);
        const Eigen::Vector3d dp = centroid[s][static_cast<size_t>(b)] - centroid[s][static_cast<size_t>(a)];
        const double v = dp.head<2>().norm() / ((b - a) * dt);
        const double z = z_low[s][static_cast<size_t>(t)];
        const double k = in_phase ? kHysteresis : 1.0;
        in_phase = z <= k * options.contact_height_m && v <= k * options.contact_speed_mps;
        on[static_cast<size_t>(t)] = in_phase;
      }
      phases[s] = Runs(on, min_gap, min_len);
      hold[s].assign(static_cast<size_t>(n), 0.0);
      for (const auto& [first, last] : phases[s]) {
        const double r = std::min<double>(ramp, 0.5 * (last - first));
        for (int t = first; t <= last; ++t) {
          hold[s][static_cast<size_t>(t)] = r <= 0 ? 0.0 : SmootherStep((t - first) / r) * SmootherStep((last - t) / r);
        }
      }
    }
  }

  void PlanCorrections() {
    // 3. Per foot and frame the correction: a yaw psi about the vertical through the foot body's
    // origin and a horizontal translation tau, both integrated so that, where hold = 1, the
    // foot's yaw and its contact point (the height-weighted sole point) stay still; anchored at 0
    // in the middle of each phase; between phases (swing) interpolated by the quintic from one
    // phase's end value to the next one's start value; held before the first and after the last.
    for (size_t s = 0; s < 2; ++s) {
      tau[s].assign(static_cast<size_t>(n), Eigen::Vector2d::Zero());
      psi[s].assign(static_cast<size_t>(n), 0.0);
      const Eigen::Index c0 = s == 0 ? 0 : static_cast<Eigen::Index>(humanoid.soles[0].size());
      const Eigen::Index nc = static_cast<Eigen::Index>(humanoid.soles[s].size());
      // Normalised contact weights of the foot's sole points at frame t.
      auto weights = [&](int t) {
        const Eigen::Matrix3Xd& P = sole_at[static_cast<size_t>(t)];
        const double z_min = P.row(2).segment(c0, nc).minCoeff();
        Eigen::VectorXd w(nc);
        for (Eigen::Index k = 0; k < nc; ++k) w[k] = std::exp(-(P(2, c0 + k) - z_min) / kContactSoftness_m);
        return Eigen::VectorXd(w / w.sum());
      };
      // The contact point of the yaw-corrected foot (horizontal), with weights w.
      auto contact = [&](int t, double yaw, const Eigen::VectorXd& w) {
        const Eigen::Vector2d p = p_in[s][static_cast<size_t>(t)].head<2>();
        const Eigen::Rotation2Dd Rz(yaw);
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        for (Eigen::Index k = 0; k < nc; ++k) c += w[k] * (p + Rz * (sole_at[static_cast<size_t>(t)].col(c0 + k).head<2>() - p));
        return c;
      };
      auto step = [&](int from, int to) {  // one trapezoidal step of the integration, from -> to
        const double sb = 0.5 * (hold[s][static_cast<size_t>(from)] + hold[s][static_cast<size_t>(to)]);
        const double dh = to > from ? yaw_step[s][static_cast<size_t>(from)] : -yaw_step[s][static_cast<size_t>(to)];
        psi[s][static_cast<size_t>(to)] = psi[s][static_cast<size_t>(from)] - sb * dh;
        const Eigen::VectorXd w = 0.5 * (weights(from) + weights(to));
        const Eigen::Vector2d moved = contact(to, psi[s][static_cast<size_t>(to)], w) - contact(from, psi[s][static_cast<size_t>(from)], w);
        tau[s][static_cast<size_t>(to)] = tau[s][static_cast<size_t>(from)] - sb * moved;
      };
      const auto& ph = phases[s];
      for (const auto& [first, last] : ph) {
        const int mid = (first + last) / 2;
        for (int t = mid; t < last; ++t) step(t, t + 1);
        for (int t = mid; t > first; --t) step(t, t - 1);
      }
      // Height: where h = 1 the contact point is on the floor (a planted foot neither hovers nor
      // sinks); h blends it in and out, so lift is 0 at the phase edges and in the swing.
      lift[s].assign(static_cast<size_t>(n), 0.0);
      for (int t = 0; t < n; ++t) {
        const double h = hold[s][static_cast<size_t>(t)];
        if (h <= 0) continue;
        const Eigen::VectorXd w = weights(t);
        const double z_c = sole_at[static_cast<size_t>(t)].row(2).segment(c0, nc).dot(w) - floor_z;
        lift[s][static_cast<size_t>(t)] = -h * z_c;
      }
      for (size_t p = 0; p < ph.size(); ++p) {
        if (p == 0) {
          for (int t = 0; t < ph[p].first; ++t) {
            tau[s][static_cast<size_t>(t)] = tau[s][static_cast<size_t>(ph[p].first)];
            psi[s][static_cast<size_t>(t)] = psi[s][static_cast<size_t>(ph[p].first)];
          }
        }
        const int a = ph[p].second, b = p + 1 < ph.size() ? ph[p + 1].first : n;
        for (int t = a + 1; t < b; ++t) {
          const double u = b < n ? SmootherStep(static_cast<double>(t - a) / (b - a)) : 0.0;
          const size_t to = static_cast<size_t>(b < n ? b : a);
          tau[s][static_cast<size_t>(t)] = tau[s][static_cast<size_t>(a)] + u * (tau[s][to] - tau[s][static_cast<size_t>(a)]);
          psi[s][static_cast<size_t>(t)] = psi[s][static_cast<size_t>(a)] + u * (psi[s][to] - psi[s][static_cast<size_t>(a)]);
        }
      }
    }
  }

  void PlanRootDrop() {
    // 3b. Root drop: where a planted goal is beyond the leg's reach, the root is lowered by a
    // smooth envelope of the drop that goal needs (the whole body moves down; both feet then
    // keep their goals by IK), at most max_root_drop_m. Needed drop of foot s at frame t, with
    // r = hip - goal and L = leg length - kReachMargin_m: the least dz >= 0 with
    // |r - dz e_z| <= L, i.e. r_z - sqrt(L^2 - |r_xy|^2). The envelope: the per-frame need
    // (capped) dilated over +-2 sigma, then Gaussian-smoothed with sigma (so it is smooth for the
    // second differences and covers >= 95 % of each need; the reach limit takes the rest).
    drop.assign(static_cast<size_t>(n), 0.0);
    for (const HumanoidJoint& hj : humanoid.joints) {
      if (hj.kind == JointKind::kFree) {
        root_z_qpos = hj.qpos_address + 2;
        root_z_dof = hj.dof_address + 2;
      }
    }
    if (options.max_root_drop_m > 0 && root_z_qpos >= 0) {
      std::vector<double> need(static_cast<size_t>(n), 0.0);
      for (int t = 0; t < n; ++t) {
        for (size_t s = 0; s < 2; ++s) {
          if (hold[s][static_cast<size_t>(t)] <= 0) continue;
          const Eigen::Vector2d& c_t = tau[s][static_cast<size_t>(t)];
          const Eigen::Vector3d goal =
              p_in[s][static_cast<size_t>(t)] + Eigen::Vector3d(c_t.x(), c_t.y(), lift[s][static_cast<size_t>(t)]);
          const Eigen::Vector3d r = hip[s][static_cast<size_t>(t)] - goal;
          const double L = feet[s].length_m - kReachMargin_m;
          const double rxy2 = r.head<2>().squaredNorm();
          const double dz = rxy2 < L * L ? r.z() - std::sqrt(L * L - rxy2) : r.z();
          need[static_cast<size_t>(t)] = std::max(need[static_cast<size_t>(t)], std::min(dz, options.max_root_drop_m));
        }
      }
      const int sigma = std::max(1, static_cast<int>(std::lround(kRootDropSigma_s / dt)));
      std::vector<double> dilated(static_cast<size_t>(n), 0.0);
      for (int t = 0; t < n; ++t) {
        for (int u = std::max(0, t - 2 * sigma); u <= std::min(n - 1, t + 2 * sigma); ++u) {
          dilated[static_cast<size_t>(t)] = std::max(dilated[static_cast<size_t>(t)], need[static_cast<size_t>(u)]);
        }
      }
      std::vector<double> kernel(static_cast<size_t>(6 * sigma + 1));
      for (int k = -3 * sigma; k <= 3 * sigma; ++k) {
        kernel[static_cast<size_t>(k + 3 * sigma)] = std::exp(-0.5 * k * k / (static_cast<double>(sigma) * sigma));
      }
      for (int t = 0; t < n; ++t) {
        double sw = 0, sv = 0;
        for (int k = -3 * sigma; k <= 3 * sigma; ++k) {
          const int u = std::clamp(t + k, 0, n - 1);  // held at the ends
          sw += kernel[static_cast<size_t>(k + 3 * sigma)];
          sv += kernel[static_cast<size_t>(k + 3 * sigma)] * dilated[static_cast<size_t>(u)];
        }
        drop[static_cast<size_t>(t)] = sv / sw;
      }
    }
  }

  // 4. and 5.: the IK of every frame, then the velocities of what it changed.
  Expected<Reference> Solve(ContactCleanupSummary* summary) {
    // 4. IK per frame and foot, warm-started from the previous frame's solution moved by the
    // input's own change of the leg; Gauss-Newton on |e|^2 + mu |q - q_in|^2 to kSolveTolerance.
    Reference out = in;
    sum.stance_phases[0] = static_cast<int>(phases[0].size());
    sum.stance_phases[1] = static_cast<int>(phases[1].size());
    SizeScratch();
    Eigen::VectorXd q(nq);
    for (int t = 0; t < n; ++t) {
      bool any = false;
      q = in.qpos.col(t);
      const double root_drop = drop[static_cast<size_t>(t)];
      if (root_drop > 0) q[root_z_qpos] -= root_drop;
      sum.max_root_drop_m = std::max(sum.max_root_drop_m, root_drop);
      for (size_t s = 0; s < 2; ++s) {
        const Eigen::Vector2d& c_t = tau[s][static_cast<size_t>(t)];
        const double yaw = psi[s][static_cast<size_t>(t)];
        const double dz = lift[s][static_cast<size_t>(t)];
        if (c_t.squaredNorm() == 0 && yaw == 0 && dz == 0 && root_drop == 0) continue;
        any = true;
        changed_any[s] = true;
        const Eigen::Vector3d p_goal =
            ReachLimited(s, t, p_in[s][static_cast<size_t>(t)] + Eigen::Vector3d(c_t.x(), c_t.y(), dz), root_drop);
        const Eigen::Matrix3d R_goal =
            Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_in[s][static_cast<size_t>(t)].toRotationMatrix();
        // Warm start: this leg as solved at t - 1, moved by the input's change from t - 1 to t.
        if (t > 0) {
          LegDifference(humanoid, feet[s].leg_joints, in.qpos.col(t - 1).data(), in.qpos.col(t).data(), &scratch[s].dq);
          for (int i = 0; i < nq; ++i) {
            if (feet[s].qpos_mask[static_cast<size_t>(i)]) q[i] = out.qpos(i, t - 1);
          }
          LegIntegrate(humanoid, feet[s].leg_joints, scratch[s].dq, q.data());
        }
        SolveLeg(s, t, p_goal, R_goal, &q);
      }
      if (!q.allFinite()) return Error{"the clean-up is not finite at t = " + std::to_string(t * dt) + " s"};
      out.qpos.col(t) = q;
      if (!any) continue;
      ++sum.corrected_frames;
      MeasureJointChange(t, q);
    }
    sum.mean_correction_m = correction_n > 0 ? correction_sum / static_cast<double>(correction_n) : 0.0;
    if (summary) *summary = sum;
    if (!sum.ik_converged || sum.max_reach_shortfall_m > options.max_unheld_m) {
      char buf[320];
      std::snprintf(buf, sizeof(buf),
                    "the planted feet are beyond the legs' reach (root lowered up to %.3f m): the foot cannot be held within "
                    "%.3f m (worst %.4f m short, %d (frame, foot) pairs more than %.3f m short, first at t = %.3f s, "
                    "IK %d unconverged)",
                    sum.max_root_drop_m, options.max_unheld_m, sum.max_reach_shortfall_m, sum.reach_limited_frames,
                    options.ik_position_tolerance_m, first_failure * dt, sum.ik_unconverged_frames);
      return Error{buf};
    }

    Differentiate(changed_any, sum.max_root_drop_m > 0, &out);
    if (!out.qvel.allFinite() || !out.qacc.allFinite()) return Error{"the cleaned velocities are not finite"};
    return out;
  }

  // 4a. The per-foot IK scratch, sized once (the IK runs for every frame and foot).
  void SizeScratch() {
    jacp.resize(3, nv);
    jacr.resize(3, nv);
    for (size_t s = 0; s < 2; ++s) {
      const long k = static_cast<long>(feet[s].leg_dofs.size());
      scratch[s].J.resize(6, k);
      scratch[s].W.resize(k, k);
      scratch[s].d0.resize(k);
      scratch[s].rhs.resize(k);
      scratch[s].dq.resize(k);
      // H_ldlt sizes itself on its first compute (assigning a size-reserved LDLT copies its
      // unset ComputationInfo: undefined behaviour UBSan reports).
    }
  }

  // 4b. Foot s's goal at frame t within the leg's reach (the root lowered by root_drop).
  Eigen::Vector3d ReachLimited(size_t s, int t, Eigen::Vector3d p_goal, double root_drop) {
    const Foot& f = feet[s];
    const double pos_tol = options.ik_position_tolerance_m;
    // The reach limit: the correction may lengthen the leg (hip to ankle) only up to
    // kReachMargin_m short of straight, softly (tanh), so the IK never has to pass the
    // stretched knee's singularity; what it cannot hold is reported.
    const Eigen::Vector3d h = hip[s][static_cast<size_t>(t)] - Eigen::Vector3d(0, 0, root_drop);
    const double l_in = (p_in[s][static_cast<size_t>(t)] - Eigen::Vector3d(0, 0, root_drop) - h).norm();
    const double l_goal = (p_goal - h).norm();
    if (l_goal > l_in) {
      // The room left to lengthen, softly positive (softplus over kReachSoftness_m): a
      // hard max(0, .) turned the limit on in one frame where the input's own leg passes
      // the margin (0.25 mm of goal in 2 ms: a 1000 rad/s^2 hip spike at heel strike).
      const double slack = (f.length_m - kReachMargin_m - l_in) / kReachSoftness_m;
      const double room = kReachSoftness_m * (slack > 30 ? slack : std::log1p(std::exp(slack)));
      const double l_new = l_in + room * std::tanh((l_goal - l_in) / room);
      const Eigen::Vector3d limited = h + (p_goal - h) * (l_new / l_goal);
      const double given_up = (limited - p_goal).norm();
      if (given_up > pos_tol) {
        ++sum.reach_limited_frames;
        if (first_failure < 0) first_failure = t;
      }
      sum.max_reach_shortfall_m = std::max(sum.max_reach_shortfall_m, given_up);
      p_goal = limited;
    }
    return p_goal;
  }

  // 4c. The IK of foot s at frame t from *q (warm-started), and its errors and correction.
  void SolveLeg(size_t s, int t, const Eigen::Vector3d& p_goal, const Eigen::Matrix3d& R_goal, Eigen::VectorXd* q_out) {
    const Foot& f = feet[s];
    Eigen::VectorXd& q = *q_out;
    const double pos_tol = options.ik_position_tolerance_m;
    const double rot_tol = options.ik_orientation_tolerance_deg / kRadToDeg;
    const int k = static_cast<int>(f.leg_dofs.size());
    Eigen::MatrixXd& J = scratch[s].J;
    Eigen::VectorXd& d0 = scratch[s].d0;
    Eigen::LDLT<Eigen::MatrixXd>& H_ldlt = scratch[s].H_ldlt;
    Eigen::MatrixXd& W = scratch[s].W;  // the regularisation (mu, the knee's off-axis directions more)
    Eigen::Matrix<double, 6, 1> e;
    const double mu = options.ik_damping * options.ik_damping;
    double pos_err = 0, rot_err = 0, last_err_norm = 0;
    for (int it = 0;; ++it) {
      mju_copy(d->qpos, q.data(), nq);
      mj_kinematics(m, d.get());
      const Eigen::Vector3d e_p = p_goal - BodyPosition(d.get(), f.body);
      const Eigen::Vector3d e_r = RotationVector(R_goal * BodyRotation(d.get(), f.body).transpose());
      pos_err = e_p.norm();
      rot_err = e_r.norm();
      if (it == options.ik_iterations) break;
      // The Jacobian and the factorization once per frame (a chord iteration): within one
      // frame's correction (< 1 mm, warm-started) the leg's Jacobian barely changes, and
      // mj_comPos + mj_jacBody were most of an iteration's cost. Refreshed if a step makes
      // the error grow by more than kRefreshSlack_m (a failed step): near the solution the damped
      // objective may trade a nanometre of error for the pose, which is no failed step (it
      // refreshed 0.8 times more per frame and foot for nothing).
      const double err_norm = std::hypot(pos_err, kRotationScale_m * rot_err);
      if (it == 0 || err_norm > last_err_norm + kRefreshSlack_m) {
        mj_comPos(m, d.get());
        mj_jacBody(m, d.get(), jacp.data(), jacr.data(), f.body);
        for (int c = 0; c < k; ++c) {
          J.block<3, 1>(0, c) = jacp.col(f.leg_dofs[static_cast<size_t>(c)]);
          J.block<3, 1>(3, c) = kRotationScale_m * jacr.col(f.leg_dofs[static_cast<size_t>(c)]);
        }
        W = mu * Eigen::MatrixXd::Identity(k, k);
        if (f.knee_column >= 0) W.block<3, 3>(f.knee_column, f.knee_column) = f.knee_weight;
        H_ldlt.compute(J.transpose() * J + W);
      }
      last_err_norm = err_norm;
      // Clamped errors (Buss & Kim 2005) for the first, large steps.
      e.head<3>() = e_p.norm() > kMaxStep_m ? Eigen::Vector3d(e_p * (kMaxStep_m / e_p.norm())) : e_p;
      e.tail<3>() = kRotationScale_m * (e_r.norm() > kMaxStep_rad ? Eigen::Vector3d(e_r * (kMaxStep_rad / e_r.norm())) : e_r);
      // d0: from the current leg pose to the input's, in the joints' tangent spaces.
      LegDifference(humanoid, f.leg_joints, q.data(), in.qpos.col(t).data(), &d0);
      // Gauss-Newton step of min |e|^2 + mu |q - q_in|^2: a strictly convex problem near the
      // solution, so the solution is a smooth function of the goal and of the input pose even
      // where the stretched leg is nearly singular (there it gives up a little of the goal
      // instead of swinging the knee), and does not depend on the warm start.
      Eigen::VectorXd& rhs = scratch[s].rhs;
      Eigen::VectorXd& dq = scratch[s].dq;
      rhs.noalias() = J.transpose() * e;
      rhs.noalias() += W * d0;
      dq = H_ldlt.solve(rhs);
      LegIntegrate(humanoid, f.leg_joints, dq, q.data());
      // qacc is a second difference over dt: converge far below what it would amplify.
      if (dq.norm() <= kSolveTolerance) break;
    }
    if (pos_err > pos_tol || rot_err > rot_tol) {
      sum.ik_converged = false;
      ++sum.ik_unconverged_frames;
      if (first_failure < 0) first_failure = t;
    }
    sum.max_ik_position_error_m = std::max(sum.max_ik_position_error_m, pos_err);
    sum.max_ik_orientation_error_deg = std::max(sum.max_ik_orientation_error_deg, rot_err * kRadToDeg);
    const double c = (BodyPosition(d.get(), f.body) - p_in[s][static_cast<size_t>(t)]).norm();
    sum.max_correction_m = std::max(sum.max_correction_m, c);
    correction_sum += c;
    ++correction_n;
  }

  // 4d. How far each leg joint of the corrected frame t turned.
  void MeasureJointChange(int t, const Eigen::VectorXd& q) {
    for (const Foot& f : feet) {
      for (size_t ji = 0; ji <= f.leg_joints.size(); ++ji) {
        const int j = ji < f.leg_joints.size() ? f.leg_joints[ji] : f.toe_joint;
        if (j < 0) continue;
        const HumanoidJoint& hj = humanoid.joints[static_cast<size_t>(j)];
        double change = 0;
        if (hj.kind == JointKind::kBall) {
          const Eigen::Quaterniond a(in.qpos(hj.qpos_address, t), in.qpos(hj.qpos_address + 1, t),
                                     in.qpos(hj.qpos_address + 2, t), in.qpos(hj.qpos_address + 3, t));
          const Eigen::Quaterniond b(q[hj.qpos_address], q[hj.qpos_address + 1], q[hj.qpos_address + 2],
                                     q[hj.qpos_address + 3]);
          change = a.angularDistance(b);
        } else {
          for (int i = 0; i < hj.num_dofs; ++i) {
            change = std::max(change, std::abs(q[hj.qpos_address + i] - in.qpos(hj.qpos_address + i, t)));
          }
        }
        sum.max_joint_change_deg = std::max(sum.max_joint_change_deg, change * kRadToDeg);
      }
    }
  }

  // 5. qvel and qacc of the changed legs (and of the root, if dropped) from the cleaned qpos.
  void Differentiate(const std::array<bool, 2>& changed_any, bool dropped, Reference* out) const {
    Eigen::VectorXd d1(nv), d2(nv), d3(nv);
    for (size_t s = 0; s < 2; ++s) {
      if (!changed_any[s]) continue;
      for (int t = 0; t < n; ++t) {
        Eigen::VectorXd vel(nv), acc(nv);
        if (t == 0 || t == n - 1) {
          const int dir = t == 0 ? 1 : -1;
          mj_differentiatePos(m, d1.data(), 1.0, out->qpos.col(t).data(), out->qpos.col(t + dir).data());
          mj_differentiatePos(m, d2.data(), 1.0, out->qpos.col(t).data(), out->qpos.col(t + 2 * dir).data());
          mj_differentiatePos(m, d3.data(), 1.0, out->qpos.col(t).data(), out->qpos.col(t + 3 * dir).data());
          vel = dir * (4.0 * d1 - d2) / (2.0 * dt);
          acc = (-5.0 * d1 + 4.0 * d2 - d3) / (dt * dt);
        } else {
          mj_differentiatePos(m, d1.data(), dt, out->qpos.col(t - 1).data(), out->qpos.col(t).data());
          mj_differentiatePos(m, d2.data(), dt, out->qpos.col(t).data(), out->qpos.col(t + 1).data());
          vel = 0.5 * (d1 + d2);
          acc = (d2 - d1) / dt;
        }
        for (int i : feet[s].leg_dofs) {
          out->qvel(i, t) = vel[i];
          out->qacc(i, t) = acc[i];
        }
      }
    }
    // The root's vertical velocity and acceleration lose the drop's (free joint: world-frame
    // linear velocity), by the same stencils on the smooth drop.
    if (dropped) {
      for (int t = 0; t < n; ++t) {
        const int a = std::max(0, t - 1), b = std::min(n - 1, t + 1);
        const int c = std::clamp(t, 1, n - 2);
        const double v_drop = (drop[static_cast<size_t>(b)] - drop[static_cast<size_t>(a)]) / ((b - a) * dt);
        const double a_drop = (drop[static_cast<size_t>(c + 1)] - 2 * drop[static_cast<size_t>(c)] + drop[static_cast<size_t>(c - 1)]) / (dt * dt);
        out->qvel(root_z_dof, t) -= v_drop;
        out->qacc(root_z_dof, t) -= a_drop;
      }
    }
  }

  const Humanoid& humanoid;
  const mjModel* m;
  const Reference& in;
  const ContactCleanupOptions& options;
  const int n, nq, nv;
  const double dt, floor_z;
  std::array<Foot, 2> feet;
  MjDataPtr d;
  // 1. The input: foot body poses, hips, sole centroids and lowest sole heights, every sole
  // point (sole_at[t]: 3 x sole points of both feet), the foot's yaw per frame step.
  std::array<std::vector<Eigen::Vector3d>, 2> p_in, centroid, hip;
  std::array<std::vector<Eigen::Quaterniond>, 2> R_in;
  std::array<std::vector<double>, 2> z_low;
  std::vector<Eigen::Matrix3Xd> sole_at;
  std::array<std::vector<double>, 2> yaw_step;
  // 2. Stance phases (first, last frame) and how much of each frame's slip they remove.
  std::array<std::vector<std::pair<int, int>>, 2> phases;
  std::array<std::vector<double>, 2> hold;
  // 3. The correction: horizontal shift, yaw and lift of each foot.
  std::array<std::vector<Eigen::Vector2d>, 2> tau;
  std::array<std::vector<double>, 2> psi, lift;
  // 3b. The root's drop, and its z in qpos and qvel.
  std::vector<double> drop;
  int root_z_qpos = -1, root_z_dof = -1;
  // 4. The IK's scratch and what it measured: the summary, the first failing frame, the mean
  // correction's sum and count, the feet it changed.
  struct IkScratch {
    Eigen::MatrixXd J, W;
    Eigen::VectorXd d0, rhs, dq;
    Eigen::LDLT<Eigen::MatrixXd> H_ldlt;
  };
  std::array<IkScratch, 2> scratch;
  RowJac jacp, jacr;
  ContactCleanupSummary sum;
  int first_failure = -1;
  double correction_sum = 0;
  long correction_n = 0;
  std::array<bool, 2> changed_any = {false, false};
};

}  // namespace

Expected<Reference> CleanFootContacts(const Humanoid& humanoid, const mjModel* m, const Reference& in,
                                      const ContactCleanupOptions& options, ContactCleanupSummary* summary) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  if (m == nullptr || m->nq != humanoid.nq || m->nv != humanoid.nv || m->nbody != humanoid.nbody) {
    return Error{"the model does not belong to the humanoid"};
  }
  const int n = in.num_frames;
  if (in.qpos.rows() != m->nq || in.qvel.rows() != m->nv || in.qacc.rows() != m->nv || in.qpos.cols() != n ||
      in.qvel.cols() != n || in.qacc.cols() != n) {
    return Error{"the reference does not belong to the humanoid (sizes)"};
  }
  if (n < 4) return Error{"the reference needs at least 4 frames for a clean-up"};
  if (!(in.dt_s > 0) || !std::isfinite(in.dt_s)) return Error{"the reference's dt_s is not positive"};
  if (!in.qpos.allFinite()) return Error{"the reference's qpos is not finite"};

  return CleanupRun(humanoid, m, in, options).Run(summary);
}

}  // namespace gaitspace::physics
