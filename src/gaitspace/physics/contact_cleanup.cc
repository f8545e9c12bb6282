#include "gaitspace/physics/contact_cleanup.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace gaitspace::physics {

namespace {

constexpr double kHysteresis = 1.5;      // a started phase continues up to 1.5x the thresholds
constexpr double kRotationScale_m = 0.1;  // m/rad: weight of the rotation error in the IK
constexpr double kMaxStep_m = 0.02;       // IK error clamp per iteration
constexpr double kMaxStep_rad = 0.1;
constexpr double kContactSoftness_m = 0.005;  // soft-min length of the contact point's height
constexpr double kSolveTolerance = 1e-9;  // m and rad
constexpr bool kHoldContact = true;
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
double SmootherStep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (s * (6.0 * s - 15.0) + 10.0);
}

struct Foot {
  int body = -1;                 // MuJoCo body of the foot segment (the ankle joint's)
  std::vector<int> leg_dofs;     // hip .. ankle dofs (the IK's columns)
  std::vector<int> leg_joints;   // skeleton joints of those dofs
  int toe_joint = -1;            // skeleton joint, -1 if none or not simulated
  std::vector<int> all_dofs;     // leg + toe dofs (rows whose qvel/qacc are recomputed)
  std::vector<bool> qpos_mask;   // (nq): qpos of this leg's joints (leg + toe)
};

struct Phase {
  int first = 0, last = 0;  // frames, inclusive
  Eigen::Vector3d p_target = Eigen::Vector3d::Zero();
  Eigen::Quaterniond R_target = Eigen::Quaterniond::Identity();
  Eigen::VectorXd toe_qpos;  // the toe joint's qpos at the middle frame
  std::vector<Eigen::Vector2d> offset;  // (last - first + 1): horizontal correction per frame
};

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
  if (!(ik_orientation_tolerance_deg > 0 && ik_orientation_tolerance_deg <= 45)) {
    return fail("ik_orientation_tolerance_deg must be in (0, 45]");
  }
  return true;
}

std::string ContactCleanupSummary::BriefReport() const {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "stance phases L %d R %d, %d frames corrected, correction max %.4f m mean %.4f m, joint change max "
                "%.2f deg, IK %s (%d unconverged, worst %.4f m %.2f deg)",
                stance_phases[0], stance_phases[1], corrected_frames, max_correction_m, mean_correction_m,
                max_joint_change_deg, ik_converged ? "converged" : "NOT converged", ik_unconverged_frames,
                max_ik_position_error_m, max_ik_orientation_error_deg);
  return buf;
}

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

  const int nq = m->nq, nv = m->nv;
  const double dt = in.dt_s;
  const double floor_z = humanoid.floor_height_m;

  // The two legs.
  std::array<Foot, 2> feet;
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
    f.all_dofs = f.leg_dofs;
    if (chain.toe >= 0 && HasDofs(humanoid.joints[static_cast<size_t>(chain.toe)])) {
      f.toe_joint = chain.toe;
      const HumanoidJoint& toe = humanoid.joints[static_cast<size_t>(chain.toe)];
      AppendJointDofs(toe, &f.all_dofs);
      MarkQpos(toe, &f.qpos_mask);
    }
  }

  MjDataPtr d(mj_makeData(m));
  if (!d) return Error{"cannot allocate MuJoCo data"};

  // 1. Per frame: the input foot poses, lowest sole point and sole centroid per foot.
  std::array<std::vector<Eigen::Vector3d>, 2> p_in, centroid;
  std::array<std::vector<Eigen::Quaterniond>, 2> R_in;
  std::array<std::vector<double>, 2> z_low;
  std::array<std::vector<Eigen::Vector2d>, 2> slip;  // contact velocity (horizontal), m/s
  std::vector<Eigen::Matrix3Xd> sole_at(static_cast<size_t>(n));
  for (int s = 0; s < 2; ++s) {
    p_in[static_cast<size_t>(s)].resize(static_cast<size_t>(n));
    centroid[static_cast<size_t>(s)].resize(static_cast<size_t>(n));
    R_in[static_cast<size_t>(s)].resize(static_cast<size_t>(n));
    z_low[static_cast<size_t>(s)].resize(static_cast<size_t>(n));
    slip[static_cast<size_t>(s)].resize(static_cast<size_t>(n));
  }
  auto sole_world = [&](const SolePoint& sp) {
    return Eigen::Vector3d(BodyPosition(d.get(), sp.body_id) + BodyRotation(d.get(), sp.body_id) * sp.p_BP);
  };
  for (int t = 0; t < n; ++t) {
    mju_copy(d->qpos, in.qpos.col(t).data(), nq);
    mj_kinematics(m, d.get());
    for (size_t s = 0; s < 2; ++s) {
      p_in[s][static_cast<size_t>(t)] = BodyPosition(d.get(), feet[s].body);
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

  // The contact's horizontal velocity: sole point velocities weighted by how low each is.
  for (size_t s = 0; s < 2; ++s) {
    const Eigen::Index c0 = s == 0 ? 0 : static_cast<Eigen::Index>(humanoid.soles[0].size());
    const Eigen::Index nc = static_cast<Eigen::Index>(humanoid.soles[s].size());
    for (int t = 0; t < n; ++t) {
      const int a = std::max(0, t - 1), b = std::min(n - 1, t + 1);
      const Eigen::Matrix3Xd& P = sole_at[static_cast<size_t>(t)];
      const double z_min = P.row(2).segment(c0, nc).minCoeff();
      Eigen::Vector2d v = Eigen::Vector2d::Zero();
      double total = 0;
      for (Eigen::Index k = c0; k < c0 + nc; ++k) {
        const double wk = std::exp(-(P(2, k) - z_min) / kContactSoftness_m);
        v += wk * (sole_at[static_cast<size_t>(b)].col(k) - sole_at[static_cast<size_t>(a)].col(k)).head<2>() / ((b - a) * dt);
        total += wk;
      }
      slip[s][static_cast<size_t>(t)] = v / total;
    }
  }

  // 2. Stance phases and their targets.
  const int min_gap = static_cast<int>(std::lround(options.min_gap_s / dt));
  const int min_len = std::max(1, static_cast<int>(std::lround(options.min_stance_s / dt)));
  std::array<std::vector<Phase>, 2> phases;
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
    for (const auto& [first, last] : Runs(on, min_gap, min_len)) {
      Phase ph;
      ph.first = first;
      ph.last = last;
      const int mid = (first + last) / 2;
      mju_copy(d->qpos, in.qpos.col(mid).data(), nq);
      mj_kinematics(m, d.get());
      const Eigen::Vector3d p_mid = BodyPosition(d.get(), feet[s].body);
      const Eigen::Matrix3d R_mid = BodyRotation(d.get(), feet[s].body);
      std::vector<Eigen::Vector3d> p_F;  // sole points in the foot frame at the middle frame
      for (const SolePoint& sp : humanoid.soles[s]) p_F.push_back(R_mid.transpose() * (sole_world(sp) - p_mid));
      // The foot box's sole normal (first four points), pointing from the sole to the foot.
      Eigen::Vector3d n_F = (p_F[1] - p_F[0]).cross(p_F[2] - p_F[0]);
      if (n_F.norm() < 1e-12) n_F = (p_F[1] - p_F[0]).cross(p_F[3] - p_F[0]);
      n_F.normalize();
      if (n_F.dot(-p_F[0]) < 0) n_F = -n_F;
      const Eigen::Matrix3d R_level =
          Eigen::Quaterniond::FromTwoVectors(R_mid * n_F, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Matrix3d R_target = R_level * R_mid;
      double low = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& q : p_F) low = std::min(low, p_mid.z() + (R_target * q).z() - floor_z);
      ph.p_target = p_mid - low * Eigen::Vector3d::UnitZ();
      ph.R_target = Eigen::Quaterniond(R_target);
      if (feet[s].toe_joint >= 0) {
        const HumanoidJoint& toe = humanoid.joints[static_cast<size_t>(feet[s].toe_joint)];
        const int tq = toe.kind == JointKind::kBall ? 4 : toe.num_dofs;
        ph.toe_qpos = in.qpos.col(mid).segment(toe.qpos_address, tq);
      }
      ph.offset.assign(static_cast<size_t>(last - first + 1), Eigen::Vector2d::Zero());
      for (int t = mid + 1; t <= last; ++t) {
        ph.offset[static_cast<size_t>(t - first)] = ph.offset[static_cast<size_t>(t - 1 - first)] -
            0.5 * dt * (slip[s][static_cast<size_t>(t - 1)] + slip[s][static_cast<size_t>(t)]);
      }
      for (int t = mid - 1; t >= first; --t) {
        ph.offset[static_cast<size_t>(t - first)] = ph.offset[static_cast<size_t>(t + 1 - first)] +
            0.5 * dt * (slip[s][static_cast<size_t>(t + 1)] + slip[s][static_cast<size_t>(t)]);
      }
      phases[s].push_back(std::move(ph));
    }
  }

  // 3. Blend weights: per foot and frame the winning phase and its weight.
  const int ramp = static_cast<int>(std::lround(options.blend_s / dt));
  std::array<std::vector<double>, 2> weight;
  std::array<std::vector<int>, 2> phase_of;
  for (size_t s = 0; s < 2; ++s) {
    weight[s].assign(static_cast<size_t>(n), 0.0);
    phase_of[s].assign(static_cast<size_t>(n), -1);
    for (size_t p = 0; p < phases[s].size(); ++p) {
      const Phase& ph = phases[s][p];
      for (int t = std::max(0, ph.first - ramp); t <= std::min(n - 1, ph.last + ramp); ++t) {
        double w = 1.0;
        if (t < ph.first) w = SmootherStep(1.0 - static_cast<double>(ph.first - t) / (ramp + 1));
        if (t > ph.last) w = SmootherStep(1.0 - static_cast<double>(t - ph.last) / (ramp + 1));
        if (w > weight[s][static_cast<size_t>(t)]) {
          weight[s][static_cast<size_t>(t)] = w;
          phase_of[s][static_cast<size_t>(t)] = static_cast<int>(p);
        }
      }
    }
  }

  // 4. IK per frame and foot.
  Reference out = in;
  ContactCleanupSummary sum;
  sum.stance_phases[0] = static_cast<int>(phases[0].size());
  sum.stance_phases[1] = static_cast<int>(phases[1].size());
  const double pos_tol = options.ik_position_tolerance_m;
  const double rot_tol = options.ik_orientation_tolerance_deg / kRadToDeg;
  const double lambda2 = options.ik_damping * options.ik_damping;
  RowJac jacp(3, nv), jacr(3, nv);
  Eigen::VectorXd q(nq), q_before(nq), q_toe(nq), v(nv), step(nv);
  double correction_sum = 0;
  long correction_n = 0;
  for (int t = 0; t < n; ++t) {
    bool any = false;
    q = in.qpos.col(t);
    for (size_t s = 0; s < 2; ++s) {
      const double w = weight[s][static_cast<size_t>(t)];
      if (w <= 0) continue;
      any = true;
      const Foot& f = feet[s];
      const Phase& ph = phases[s][static_cast<size_t>(phase_of[s][static_cast<size_t>(t)])];
      Eigen::Vector3d p_goal, R_dummy;
      Eigen::Matrix3d R_goal;
      if (kHoldContact) {
        const int te = std::clamp(t, ph.first, ph.last);
        p_goal = p_in[s][static_cast<size_t>(t)];
        p_goal.head<2>() += w * ph.offset[static_cast<size_t>(te - ph.first)];
        R_goal = R_in[s][static_cast<size_t>(t)].toRotationMatrix();
      } else {
        p_goal = p_in[s][static_cast<size_t>(t)] + w * (ph.p_target - p_in[s][static_cast<size_t>(t)]);
        R_goal = R_in[s][static_cast<size_t>(t)].slerp(w, ph.R_target).toRotationMatrix();
      }
      // The toe: w of the way from its input angle to its middle-frame angle.
      if (!kHoldContact && f.toe_joint >= 0) {
        const HumanoidJoint& toe = humanoid.joints[static_cast<size_t>(f.toe_joint)];
        q_toe = q;
        q_toe.segment(toe.qpos_address, ph.toe_qpos.size()) = ph.toe_qpos;
        mj_differentiatePos(m, v.data(), 1.0, q.data(), q_toe.data());
        step.setZero();
        for (int k = 0; k < toe.num_dofs; ++k) step[toe.dof_address + k] = w * v[toe.dof_address + k];
        q_before = q;
        mj_integratePos(m, q.data(), step.data(), 1.0);
        for (int i = 0; i < toe.qpos_address; ++i) q[i] = q_before[i];
        for (int i = toe.qpos_address + static_cast<int>(ph.toe_qpos.size()); i < nq; ++i) q[i] = q_before[i];
      }
      const int k = static_cast<int>(f.leg_dofs.size());
      Eigen::MatrixXd J(6, k);
      Eigen::Matrix<double, 6, 1> e;
      double pos_err = 0, rot_err = 0;
      for (int it = 0;; ++it) {
        mju_copy(d->qpos, q.data(), nq);
        mj_kinematics(m, d.get());
        const Eigen::Vector3d e_p = p_goal - BodyPosition(d.get(), f.body);
        const Eigen::Vector3d e_r = RotationVector(R_goal * BodyRotation(d.get(), f.body).transpose());
        pos_err = e_p.norm();
        rot_err = e_r.norm();
        // Converge far below the tolerances: qacc is a second difference over 1 ms, so 1e-4 m of
        // IK noise would be 100 m/s^2.
        if ((pos_err <= kSolveTolerance && rot_err <= kSolveTolerance) || it == options.ik_iterations) break;
        mj_comPos(m, d.get());
        mj_jacBody(m, d.get(), jacp.data(), jacr.data(), f.body);
        for (int c = 0; c < k; ++c) {
          J.block<3, 1>(0, c) = jacp.col(f.leg_dofs[static_cast<size_t>(c)]);
          J.block<3, 1>(3, c) = kRotationScale_m * jacr.col(f.leg_dofs[static_cast<size_t>(c)]);
        }
        // Clamped steps (Buss & Kim 2005): DLS with a large error takes |e| / 2 lambda steps.
        e.head<3>() = e_p.norm() > kMaxStep_m ? Eigen::Vector3d(e_p * (kMaxStep_m / e_p.norm())) : e_p;
        e.tail<3>() = kRotationScale_m * (e_r.norm() > kMaxStep_rad ? Eigen::Vector3d(e_r * (kMaxStep_rad / e_r.norm())) : e_r);
        const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
        const Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(e);
        step.setZero();
        for (int c = 0; c < k; ++c) step[f.leg_dofs[static_cast<size_t>(c)]] = dq[c];
        q_before = q;
        mj_integratePos(m, q.data(), step.data(), 1.0);
        for (int i = 0; i < nq; ++i) {
          if (!f.qpos_mask[static_cast<size_t>(i)]) q[i] = q_before[i];
        }
      }
      if (pos_err > pos_tol || rot_err > rot_tol) {
        sum.ik_converged = false;
        ++sum.ik_unconverged_frames;
      }
      sum.max_ik_position_error_m = std::max(sum.max_ik_position_error_m, pos_err);
      sum.max_ik_orientation_error_deg = std::max(sum.max_ik_orientation_error_deg, rot_err * kRadToDeg);
      const double c = (BodyPosition(d.get(), f.body) - p_in[s][static_cast<size_t>(t)]).norm();
      sum.max_correction_m = std::max(sum.max_correction_m, c);
      correction_sum += c;
      ++correction_n;
    }
    if (!any) continue;
    if (!q.allFinite()) return Error{"the clean-up is not finite at t = " + std::to_string(t * dt) + " s"};
    ++sum.corrected_frames;
    out.qpos.col(t) = q;
    // How far each leg joint turned.
    for (const Foot& f : feet) {
      std::vector<int> joints = f.leg_joints;
      if (f.toe_joint >= 0) joints.push_back(f.toe_joint);
      for (int j : joints) {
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
  sum.mean_correction_m = correction_n > 0 ? correction_sum / static_cast<double>(correction_n) : 0.0;

  // 5. qvel and qacc of the changed legs from the cleaned qpos.
  Eigen::VectorXd d1(nv), d2(nv), d3(nv);
  for (size_t s = 0; s < 2; ++s) {
    const std::vector<double>& w = weight[s];
    auto changed = [&](int t) { return t >= 0 && t < n && w[static_cast<size_t>(t)] > 0; };
    for (int t = 0; t < n; ++t) {
      Eigen::VectorXd vel(nv), acc(nv);
      if (t == 0 || t == n - 1) {
        const int dir = t == 0 ? 1 : -1;
        if (!(changed(t) || changed(t + dir) || changed(t + 2 * dir) || changed(t + 3 * dir))) continue;
        mj_differentiatePos(m, d1.data(), 1.0, out.qpos.col(t).data(), out.qpos.col(t + dir).data());
        mj_differentiatePos(m, d2.data(), 1.0, out.qpos.col(t).data(), out.qpos.col(t + 2 * dir).data());
        mj_differentiatePos(m, d3.data(), 1.0, out.qpos.col(t).data(), out.qpos.col(t + 3 * dir).data());
        vel = dir * (4.0 * d1 - d2) / (2.0 * dt);
        acc = (-5.0 * d1 + 4.0 * d2 - d3) / (dt * dt);
      } else {
        if (!(changed(t - 1) || changed(t) || changed(t + 1))) continue;
        mj_differentiatePos(m, d1.data(), dt, out.qpos.col(t - 1).data(), out.qpos.col(t).data());
        mj_differentiatePos(m, d2.data(), dt, out.qpos.col(t).data(), out.qpos.col(t + 1).data());
        vel = 0.5 * (d1 + d2);
        acc = (d2 - d1) / dt;
      }
      for (int i : feet[s].all_dofs) {
        out.qvel(i, t) = vel[i];
        out.qacc(i, t) = acc[i];
      }
    }
  }
  if (!out.qvel.allFinite() || !out.qacc.allFinite()) return Error{"the cleaned velocities are not finite"};
  if (summary) *summary = sum;
  return out;
}

}  // namespace gaitspace::physics
