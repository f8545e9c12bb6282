#include "controllers/whole_body_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>

namespace gaitspace::controllers {
namespace {
// The planned torques of limited dofs stay this fraction inside the limits.
constexpr double kLimitMargin = 0.95;
// kMuJoCo: a dof the plan drives to its limit is held this fraction inside it.
constexpr double kClampFraction = 0.999;
// kMuJoCo: a reference foot body this fast swings (stance feet < 0.1 m/s, swing 2-5 m/s).
constexpr double kSwingSpeed_mps = 1.0;
}  // namespace

bool WholeBodyOptions::IsValid(std::string* error) const {
  if (!gains.IsValid(error)) return false;
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(residual_weight > 0 && std::isfinite(residual_weight)))
    return fail("WholeBodyOptions.residual_weight must be > 0");
  if (!(inertia_floor > 0 && std::isfinite(inertia_floor))) return fail("WholeBodyOptions.inertia_floor must be > 0");
  if (!(contact_weight >= 0 && std::isfinite(contact_weight)))
    return fail("WholeBodyOptions.contact_weight must be >= 0");
  if (!(contact_damping >= 0 && std::isfinite(contact_damping))) {
    return fail("WholeBodyOptions.contact_damping must be >= 0");
  }
  if (!(regularization >= 0 && std::isfinite(regularization)))
    return fail("WholeBodyOptions.regularization must be >= 0");
  if (!(release_height_m > 0)) return fail("WholeBodyOptions.release_height_m must be > 0");
  if (!(limit_weight >= 0 && std::isfinite(limit_weight))) return fail("WholeBodyOptions.limit_weight must be >= 0");
  if (!(torque_weight >= 0 && std::isfinite(torque_weight))) return fail("WholeBodyOptions.torque_weight must be >= 0");
  if (!(law_weight > 0 && std::isfinite(law_weight))) return fail("WholeBodyOptions.law_weight must be > 0");
  if (!(law_residual_weight > 0 && std::isfinite(law_residual_weight)))
    return fail("WholeBodyOptions.law_residual_weight must be > 0");
  if (!(root_weight > 0 && std::isfinite(root_weight))) return fail("WholeBodyOptions.root_weight must be > 0");
  if (law_passes < 1) return fail("WholeBodyOptions.law_passes must be >= 1");
  if (!(root_xy_omega > 0 && root_xy_omega <= 100)) return fail("WholeBodyOptions.root_xy_omega must be in (0, 100]");
  if (!(swing_clearance_m >= 0 && swing_clearance_m <= 0.1))
    return fail("WholeBodyOptions.swing_clearance_m must be in [0, 0.1]");
  if (!(swing_weight > 0 && std::isfinite(swing_weight))) return fail("WholeBodyOptions.swing_weight must be > 0");
  if (!(stance_leg_weight > 0 && stance_leg_weight <= 1))
    return fail("WholeBodyOptions.stance_leg_weight must be in (0, 1]");
  if (control_stride < 1) return fail("WholeBodyOptions.control_stride must be >= 1");
  return true;
}

WholeBodyOptions WholeBodyOptions::Hold() {
  WholeBodyOptions o;
  o.contact_law = ContactLaw::kHold;
  o.gains.omega = 10.0;
  o.root_xy_omega = 10.0;  // the root as every other coordinate
  o.torque_weight = 0.1;
  o.swing_clearance_m = 0.0;  // planned for the law only
  o.control_stride = 1;
  return o;
}

Status WholeBodyController::Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) {
  (void)d;
  std::string why;
  if (!options_.IsValid(&why)) return Error{why};
  if (m->nv < 6 || m->jnt_type[0] != mjJNT_FREE) return Error{"whole-body tracking needs a free-floating root"};
  if (options_.contact_law == ContactLaw::kMuJoCo && m->opt.cone != mjCONE_PYRAMIDAL)
    return Error{"whole-body tracking: MuJoCo's contact law is planned for pyramidal friction cones only"};
  calls_ = 0;
  is_sole_body_.assign(static_cast<size_t>(m->nbody), 0);
  for (int side = 0; side < 2; ++side) {
    for (const physics::SolePoint& p : humanoid.soles[static_cast<size_t>(side)]) {
      if (p.body_id > 0 && p.body_id < m->nbody)
        is_sole_body_[static_cast<size_t>(p.body_id)] = static_cast<char>(1 + side);
    }
  }
  floor_z_ = humanoid.floor_height_m;
  soles_ = humanoid.soles;
  for (int side = 0; side < 2; ++side) {
    const std::vector<physics::SolePoint>& s = humanoid.soles[static_cast<size_t>(side)];
    const bool ok = !s.empty() && s.front().body_id > 0 && s.front().body_id < m->nbody;
    foot_body_[static_cast<size_t>(side)] = ok ? s.front().body_id : -1;
  }
  limit_inv_.setZero(m->nv);
  limited_.clear();
  for (int i = 6; i < m->nv; ++i) {
    const double limit = humanoid.dofs[static_cast<size_t>(i)].torque_limit_nm;
    limit_inv_[i] = limit > 0 ? 1.0 / limit : 0.0;
    const physics::JointClass jc = humanoid.dofs[static_cast<size_t>(i)].joint_class;
    if (limit > 0 && options_.limit_weight > 0 &&
        (jc == physics::JointClass::kAnkle || jc == physics::JointClass::kToe)) {
      limited_.push_back(i);
    }
  }
  // Each leg: the dofs of the bodies from a sole body up to (not including) the root body.
  for (int side = 0; side < 2; ++side) {
    std::vector<char> in(static_cast<size_t>(m->nv), 0);
    for (const physics::SolePoint& p : humanoid.soles[static_cast<size_t>(side)]) {
      for (int b = p.body_id; b > 1 && b < m->nbody; b = m->body_parentid[b]) {
        for (int k = 0; k < m->body_dofnum[b]; ++k) in[static_cast<size_t>(m->body_dofadr[b] + k)] = 1;
      }
    }
    leg_dofs_[static_cast<size_t>(side)].clear();
    for (int i = 6; i < m->nv; ++i)
      if (in[static_cast<size_t>(i)]) leg_dofs_[static_cast<size_t>(side)].push_back(i);
  }
  d_ref_.reset(mj_makeData(m));
  if (!d_ref_) return Error{"whole-body tracking: cannot allocate MuJoCo data"};
  physics::NnlsOptions no;
  no.regularization = options_.regularization;
  no.warm_start = true;  // consecutive steps give similar problems; same answer as a cold start
  // nv free accelerations against 4 edges per contact: the active-set iterations then factor
  // only the loaded edges.
  no.eliminate_free = true;
  solver_.set_options(no);
  solver_.ForgetWarmStart();
  return {};
}

Status WholeBodyController::Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference,
                                    ControlOutput* out) {
  // Between plans the last one's torques and assist are applied again; its accelerations are not
  // reported, since the rollout compares them with the step MuJoCo simulates.
  if (calls_++ % options_.control_stride != 0) {
    out->joint_torque = held_.joint_torque;
    out->root_wrench = held_.root_wrench;
    out->planned_contacts = held_.planned_contacts;
    out->planned_contact_force = held_.planned_contact_force;
    out->planned_qacc.resize(0);
    return {};
  }
  Status st = Plan(m, d, reference, out);
  if (st) held_ = *out;
  return st;
}

Status WholeBodyController::Plan(const mjModel* m, const mjData* d, const ReferenceSample& reference,
                                 ControlOutput* out) {
  const int nv = m->nv;
  M_.resize(nv, nv);
  mj_fullM(m, M_.data(), d->qM);  // symmetric: row- and column-major agree
  err_.resize(nv);
  PositionError(m, d->qpos, reference.qpos.data(), err_.data());
  const Eigen::Map<const Eigen::VectorXd> v(d->qvel, nv);
  const double kp = options_.gains.omega * options_.gains.omega;
  const double kd = 2.0 * options_.gains.zeta * options_.gains.omega;
  a_des_ = reference.qacc + kp * err_ + kd * (reference.qvel - v);
  // The root's horizontal position has gains of its own (header: root_xy_omega).
  const double wr = options_.root_xy_omega;
  for (int i = 0; i < 2; ++i) a_des_[i] = reference.qacc[i] + wr * wr * err_[i] + 2.0 * wr * (reference.qvel[i] - v[i]);
  c_ = Eigen::Map<const Eigen::VectorXd>(d->qfrc_bias, nv) - Eigen::Map<const Eigen::VectorXd>(d->qfrc_passive, nv);
  w_inv_ = M_.diagonal().cwiseMax(options_.inertia_floor).cwiseInverse();
  if (options_.contact_law == ContactLaw::kMuJoCo) return ComputeLaw(m, d, reference, out);

  // Sole contacts MuJoCo has.
  edges_.clear();
  std::vector<int> foot_of;
  std::vector<const mjContact*> cons;
  double lowest_ref[2] = {0, 0};  // per side, the reference's lowest sole point (world z)
  if (options_.release_height_m < kNoRelease) {
    mju_copy(d_ref_->qpos, reference.qpos.data(), m->nq);
    mj_kinematics(m, d_ref_.get());
    for (int side = 0; side < 2; ++side) {
      lowest_ref[side] = std::numeric_limits<double>::infinity();
      for (const physics::SolePoint& sp : soles_[static_cast<size_t>(side)]) {
        lowest_ref[side] = std::min(lowest_ref[side], physics::SolePointInWorld(d_ref_.get(), sp).z());
      }
    }
  }
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    int foot = -1;
    if (b1 == 0 && is_sole_body_[static_cast<size_t>(b2)]) foot = b2;
    if (b2 == 0 && is_sole_body_[static_cast<size_t>(b1)]) foot = b1;
    if (foot < 0) continue;
    if (options_.release_height_m < kNoRelease) {
      // The contact point carried by its foot into the reference pose: released when the
      // reference has it higher than release_height_m above both the floor and that foot's
      // lowest sole point (heel-off; a reference that floats or a body that sank keeps it).
      const Eigen::Map<const Eigen::Vector3d> p(con.pos), xb(d->xpos + 3 * foot), xr(d_ref_->xpos + 3 * foot);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * foot),
          Rr(d_ref_->xmat + 9 * foot);
      const Eigen::Vector3d p_ref = xr + Rr * (R.transpose() * (p - xb));
      const int side = is_sole_body_[static_cast<size_t>(foot)] - 1;
      if (p_ref.z() - std::min(floor_z_, lowest_ref[side]) > options_.release_height_m) continue;
    }
    // The normal points from geom1 to geom2: the force on geom2 is along it.
    const Eigen::Map<const Eigen::Vector3d> n(con.frame), t1(con.frame + 3), t2(con.frame + 6);
    const Eigen::Vector3d nf = foot == b2 ? Eigen::Vector3d(n) : Eigen::Vector3d(-n);
    const double mu = con.friction[0];
    Eigen::Matrix<double, 3, 4> e;
    e.col(0) = nf + mu * t1;
    e.col(1) = nf - mu * t1;
    e.col(2) = nf + mu * t2;
    e.col(3) = nf - mu * t2;
    edges_.push_back(e);
    foot_of.push_back(foot);
    cons.push_back(&con);
  }
  const int k = static_cast<int>(cons.size());
  const int nb = 4 * k;
  G_.resize(nv, nb);
  Jc_.resize(3 * k, nv);
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, nv);
  for (int c = 0; c < k; ++c) {
    mj_jac(m, d, jacp.data(), nullptr, cons[static_cast<size_t>(c)]->pos, foot_of[static_cast<size_t>(c)]);
    Jc_.middleRows(3 * c, 3) = jacp;
    G_.middleCols(4 * c, 4) = jacp.transpose() * edges_[static_cast<size_t>(c)];
  }
  vc_ = Jc_ * v;
  const auto A = G_.topRows<6>();

  // Tracking metric H = W + w_c^2 J^T J and its unconstrained minimiser (header, step 3).
  const auto Mr = M_.topRows<6>();
  const double wc2 = options_.contact_weight * options_.contact_weight;
  H_ = w_inv_.cwiseInverse().asDiagonal();
  Eigen::VectorXd g = w_inv_.cwiseInverse().cwiseProduct(a_des_);
  if (k > 0 && wc2 > 0) {
    H_.noalias() += wc2 * Jc_.transpose() * Jc_;
    g.noalias() -= wc2 * options_.contact_damping * (Jc_.transpose() * vc_);
  }
  const Eigen::LLT<Eigen::MatrixXd> hllt(H_);
  if (hllt.info() != Eigen::Success) return Error{"whole-body tracking: singular tracking metric"};
  a_u_ = hllt.solve(g);
  const Eigen::MatrixXd X = hllt.solve(Mr.transpose());  // (nv x 6)
  const Eigen::Matrix<double, 6, 6> S = Mr * X;
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(S);
  if (llt.info() != Eigen::Success) return Error{"whole-body tracking: singular root inertia"};
  P_ = X * llt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  const Eigen::Matrix<double, 6, 6> Linv = llt.matrixL().solve(Eigen::Matrix<double, 6, 6>::Identity());
  const Eigen::Matrix<double, 6, 1> b = Mr * a_u_ + c_.head<6>();

  // The least-squares problem over z = [x >= 0; s >= 0; r], s the torque-limit slacks.
  // tau = M qacc + c - G x = tau_0 + (M P A - G) x + M P r (header, step 3).
  const bool assist = options_.assist;
  const int nl = static_cast<int>(limited_.size());
  const int ns = 2 * nl;
  const int nbounded = nb + ns;
  const int nz = nbounded + (assist ? 6 : 0);
  const bool torque_rows = options_.torque_weight > 0;
  const int rows = 6 + (assist ? 6 : 0) + (torque_rows ? nv - 6 : 0) + ns;
  A_ls_.setZero(rows, nz);
  b_ls_.setZero(rows);
  // Tracking: L^-1 (A x + r - b).
  A_ls_.topLeftCorner(6, nb) = Linv * A;
  b_ls_.head<6>() = Linv * b;
  int row = 6;
  if (assist) {
    A_ls_.block(0, nbounded, 6, 6) = Linv;
    A_ls_.block(row, nbounded, 6, 6) = std::sqrt(options_.residual_weight) * Linv;
    row += 6;
  }
  const Eigen::MatrixXd MP = M_.bottomRows(nv - 6) * P_;  // (nv - 6 x 6)
  const Eigen::VectorXd tau0 = M_.bottomRows(nv - 6) * (a_u_ - P_ * b) + c_.tail(nv - 6);
  // (nv - 6 x nb). Without contacts G_ (and, with no other unknowns, A_ls_) has no storage, and
  // a block of it would offset a null pointer (undefined, though harmless, inside Eigen).
  Tx_ = MP * A;
  if (nb > 0) Tx_ -= G_.bottomRows(nv - 6);
  if (torque_rows) {
    // Effort: w_t tau_i / L_i -> 0 (picks the contact-force distribution within the limits).
    const Eigen::VectorXd s_t = options_.torque_weight * limit_inv_.tail(nv - 6);
    if (nb > 0) A_ls_.block(row, 0, nv - 6, nb) = s_t.asDiagonal() * Tx_;
    if (assist) A_ls_.block(row, nbounded, nv - 6, 6) = s_t.asDiagonal() * MP;
    b_ls_.segment(row, nv - 6) = -s_t.cwiseProduct(tau0);
    row += nv - 6;
  }
  // Limits of the distal dofs, as equalities with non-negative slacks weighted w_l / L:
  // tau_i + s_u = L' and tau_i - s_l = -L' (L' = kLimitMargin L), so |tau_i| <= L' up to 1 / w_l.
  for (int j = 0; j < nl; ++j) {
    const int i = limited_[static_cast<size_t>(j)] - 6;
    const double w = options_.limit_weight * limit_inv_[i + 6];
    const double L = kLimitMargin / limit_inv_[i + 6];
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      if (nb > 0) A_ls_.block(row, 0, 1, nb) = w * Tx_.row(i);
      if (assist) A_ls_.block(row, nbounded, 1, 6) = w * MP.row(i);
      A_ls_(row, nb + 2 * j + side) = w * sign;
      b_ls_[row] = w * (sign * L - tau0[i]);
      ++row;
    }
  }
  if (Status st = solver_.Solve(A_ls_, b_ls_, nbounded, &z_, &summary_); !st) {
    return Error{"whole-body tracking: " + st.error()};
  }
  Eigen::Matrix<double, 6, 1> r = Eigen::Matrix<double, 6, 1>::Zero();
  if (assist) r = z_.tail<6>();
  const Eigen::VectorXd x = z_.head(nb);
  const Eigen::Matrix<double, 6, 1> e = b - A * x - r;
  qacc_ = a_u_ - P_ * e;
  tau_ = M_ * qacc_ + c_ - G_ * x;
  out->joint_torque = tau_;
  out->joint_torque.head<6>().setZero();
  out->root_wrench = r;
  out->planned_qacc = qacc_;
  out->planned_contacts = k;
  out->planned_contact_force.setZero();
  for (int c = 0; c < k; ++c) out->planned_contact_force += edges_[static_cast<size_t>(c)] * x.segment<4>(4 * c);
  return {};
}

Status WholeBodyController::ComputeLaw(const mjModel* m, const mjData* d, const ReferenceSample& reference,
                                       ControlOutput* out) {
  const int nv = m->nv;
  // Every constraint row MuJoCo has: contact pyramid edges (only the soles collide, but any
  // contact is planned with, between whichever bodies it joins).
  int ne = 0;
  bool touches[2] = {false, false};  // the foot of this side has a contact (stance_leg_weight)
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    for (int g : {con.geom1, con.geom2}) {
      const int b = m->geom_bodyid[g];
      if (b > 0 && is_sole_body_[static_cast<size_t>(b)]) touches[is_sole_body_[static_cast<size_t>(b)] - 1] = true;
    }
    if (con.efc_address < 0) continue;
    if (con.dim != 1 && con.dim != 3)
      return Error{"whole-body tracking: contact dimension " + std::to_string(con.dim) + " is not planned (1 or 3)"};
    ne += con.dim == 1 ? 1 : 4;
  }
  if (ne != d->nefc) return Error{"whole-body tracking: constraints other than contacts are not planned"};
  Je_.resize(ne, nv);
  R_.resize(ne);
  aref_.resize(ne);
  edge_dir_.resize(static_cast<size_t>(ne));
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> j1(3, nv), j2(3, nv);
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    if (con.efc_address < 0) continue;
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    // The relative velocity of body 2 against body 1 at the contact point; the contact frame's
    // normal points from geom1 to geom2, so an edge's force acts on body 2 along it.
    mj_jac(m, d, j1.data(), nullptr, con.pos, b1);
    mj_jac(m, d, j2.data(), nullptr, con.pos, b2);
    const Eigen::Matrix<double, 3, Eigen::Dynamic> jd = j2 - j1;
    const Eigen::Map<const Eigen::Vector3d> n(con.frame), t1(con.frame + 3), t2(con.frame + 6);
    // MuJoCo's pyramid edge order: n + mu_1 t_1, n - mu_1 t_1, n + mu_2 t_2, n - mu_2 t_2.
    Eigen::Matrix<double, 3, 4> e;
    int rows = 1;
    e.col(0) = n;
    if (con.dim == 3) {
      rows = 4;
      e.col(0) = n + con.friction[0] * t1;
      e.col(1) = n - con.friction[0] * t1;
      e.col(2) = n + con.friction[1] * t2;
      e.col(3) = n - con.friction[1] * t2;
    }
    const bool world_is_1 = b1 == 0;
    for (int j = 0; j < rows; ++j) {
      const int row = con.efc_address + j;
      Je_.row(row) = e.col(j).transpose() * jd;
      R_[row] = d->efc_R[row];
      aref_[row] = d->efc_aref[row];
      edge_dir_[static_cast<size_t>(row)] = world_is_1 ? Eigen::Vector3d(e.col(j)) : Eigen::Vector3d(-e.col(j));
    }
  }
  Eigen::VectorXd sqrt_w = w_inv_.cwiseInverse().cwiseSqrt();
  if (options_.stance_leg_weight < 1) {
    // A leg whose foot touches the floor is posed by the root and the contact: its own joint
    // targets are tracked at a fraction of the weight, so the foot may accelerate as the
    // contact law needs (friction comes only with the foot's acceleration along the floor).
    const double f = std::sqrt(options_.stance_leg_weight);
    for (int side = 0; side < 2; ++side)
      if (touches[side])
        for (int i : leg_dofs_[static_cast<size_t>(side)]) sqrt_w[i] *= f;
  }
  const Eigen::Matrix<double, 6, 1> wr = w_inv_.head<6>().cwiseSqrt();  // W_r^-1/2
  const bool assist = options_.assist;
  const double root_scale = assist ? std::sqrt(options_.law_residual_weight) : options_.root_weight;
  const bool torque_rows = options_.torque_weight > 0;
  const Eigen::VectorXd s_t = options_.torque_weight * limit_inv_.tail(nv - 6);
  const auto Mr = M_.topRows<6>();
  const auto Mj = M_.bottomRows(nv - 6);
  const double kw = options_.law_weight;

  // Swing clearance: a foot the reference swings whose lowest simulated sole point is below
  // swing_clearance_m gets a row lifting that point (header). The reference's kinematics are
  // made only when a foot is that low.
  nswing_ = 0;
  swing_rows_.resize(2, nv);
  if (options_.swing_clearance_m > 0) {
    const physics::SolePoint* lowest[2] = {nullptr, nullptr};
    Eigen::Vector3d p_low[2];
    for (int side = 0; side < 2; ++side) {
      p_low[side] = Eigen::Vector3d(0, 0, 1e300);
      if (foot_body_[static_cast<size_t>(side)] < 0) continue;
      for (const physics::SolePoint& sp : soles_[static_cast<size_t>(side)]) {
        const Eigen::Vector3d p = physics::SolePointInWorld(d, sp);
        if (p.z() < p_low[side].z()) {
          p_low[side] = p;
          lowest[side] = &sp;
        }
      }
      if (p_low[side].z() - floor_z_ >= options_.swing_clearance_m) lowest[side] = nullptr;
    }
    if (lowest[0] != nullptr || lowest[1] != nullptr) {
      mju_copy(d_ref_->qpos, reference.qpos.data(), m->nq);
      mj_kinematics(m, d_ref_.get());
      mj_comPos(m, d_ref_.get());
    }
    const Eigen::Map<const Eigen::VectorXd> v(d->qvel, nv);
    const double omega = options_.gains.omega, w = options_.swing_weight;
    jac_.resize(3, nv);
    for (int side = 0; side < 2; ++side) {
      if (lowest[side] == nullptr) continue;
      mj_jacBody(m, d_ref_.get(), jac_.data(), nullptr, foot_body_[static_cast<size_t>(side)]);
      if ((jac_ * reference.qvel).head<2>().norm() < kSwingSpeed_mps) continue;  // a stance foot
      const double z = p_low[side].z() - floor_z_;
      mj_jac(m, d, jac_.data(), nullptr, p_low[side].data(), lowest[side]->body_id);
      swing_rows_.row(nswing_) = w * jac_.row(2);
      swing_rhs_[nswing_] = w * (omega * omega * (options_.swing_clearance_m - z) - 2.0 * omega * jac_.row(2).dot(v));
      ++nswing_;
    }
  }
  const int nsw = nswing_;

  // Active set: every edge starts loaded; an edge the plan leaves unloaded and separating is
  // dropped, one MuJoCo would load is taken back (complementarity of MuJoCo's law, below).
  active_.assign(static_cast<size_t>(ne), 1);
  clamped_.clear();
  x_.setZero(ne);
  y_.setZero(ne);
  passes_ = 0;
  for (int pass = 0; pass < options_.law_passes; ++pass) {
    ++passes_;
    act_.clear();
    for (int i = 0; i < ne; ++i)
      if (active_[static_cast<size_t>(i)]) act_.push_back(i);
    const int na = static_cast<int>(act_.size());
    const int nz = na + nv;
    const int nclamped = static_cast<int>(clamped_.size());
    const int rows = na + 6 + (torque_rows ? nv - 6 : 0) + nclamped + nsw;
    A_ls_.setZero(rows, nz);
    b_ls_.setZero(rows);
    // Tracking, |W^1/2 (qacc - a_des)|^2: diagonal, so the solver's weights pulling qacc to
    // a_des rather than rows of A (the same problem without them in the normal matrix).
    track_w_.assign(static_cast<size_t>(nz), 0.0);
    track_t_.assign(static_cast<size_t>(nz), 0.0);
    for (int i = 0; i < nv; ++i) {
      track_w_[static_cast<size_t>(na + i)] = sqrt_w[i] * sqrt_w[i];
      track_t_[static_cast<size_t>(na + i)] = a_des_[i];
    }
    // MuJoCo's law on a loaded edge e: J_e qacc = aref_e - R_e x_e.
    for (int k = 0; k < na; ++k) {
      const int e = act_[static_cast<size_t>(k)];
      A_ls_.block(k, na, 1, nv) = kw * Je_.row(e);
      A_ls_(k, k) = kw * R_[e];
      b_ls_[k] = kw * aref_[e];
    }
    int row = na;
    // Root rows of the equations of motion, r = M_r qacc + c_r - J_r^T x: the residual's cost
    // (assist on) or held to zero (assist off).
    A_ls_.block(row, na, 6, nv) = root_scale * wr.asDiagonal() * Mr;
    for (int k = 0; k < na; ++k)
      A_ls_.block(row, k, 6, 1) = -root_scale * wr.cwiseProduct(Je_.row(act_[static_cast<size_t>(k)]).head<6>().transpose());
    b_ls_.segment<6>(row) = -root_scale * wr.cwiseProduct(c_.head<6>());
    row += 6;
    if (torque_rows) {
      // Effort: tau_j = M_j qacc + c_j - J_j^T x, w_t tau_i / L_i -> 0.
      A_ls_.block(row, na, nv - 6, nv) = s_t.asDiagonal() * Mj;
      for (int k = 0; k < na; ++k)
        A_ls_.block(row, k, nv - 6, 1) = -s_t.cwiseProduct(Je_.row(act_[static_cast<size_t>(k)]).tail(nv - 6).transpose());
      b_ls_.segment(row, nv - 6) = -s_t.cwiseProduct(c_.tail(nv - 6));
      row += nv - 6;
    }
    // Torque limits the plan reached: tau_i = +-kClampFraction L_i, held by rows 100x the root
    // weight (so the rollout's clamp never changes what was planned; at 1x they traded against
    // the law rows and 1/3 of the steps still clamped).
    for (const auto& [i, sign] : clamped_) {
      const double w = 100.0 * options_.root_weight * limit_inv_[i];
      A_ls_.block(row, na, 1, nv) = w * M_.row(i);
      for (int k = 0; k < na; ++k) A_ls_(row, k) = -w * Je_(act_[static_cast<size_t>(k)], i);
      b_ls_[row] = w * (sign * kClampFraction / limit_inv_[i] - c_[i]);
      ++row;
    }
    // Swing clearance rows: w_s J_z qacc = w_s (omega^2 (c - z) - 2 omega v_z).
    if (nsw > 0) {
      A_ls_.block(row, na, nsw, nv) = swing_rows_.topRows(nsw);
      b_ls_.segment(row, nsw) = swing_rhs_.head(nsw);
      row += nsw;
    }
    if (Status st = solver_.Solve(A_ls_, b_ls_, na, track_w_, track_t_, &z_, &summary_); !st) {
      return Error{"whole-body tracking: " + st.error()};
    }
    qacc_ = z_.segment(na, nv);
    x_.setZero(ne);
    for (int k = 0; k < na; ++k) x_[act_[static_cast<size_t>(k)]] = z_[k];
    // Law residual y = J qacc + R x - aref: MuJoCo loads an edge exactly when J qacc < aref.
    y_ = Je_ * qacc_ + R_.cwiseProduct(x_) - aref_;
    bool changed = false;
    for (int e = 0; e < ne; ++e) {
      const double tol = 1e-9 * (1.0 + std::abs(aref_[e]));
      char& a = active_[static_cast<size_t>(e)];
      if (a && x_[e] <= 0 && y_[e] > tol) {
        a = 0;  // unloaded and separating: MuJoCo gives it no force
        changed = true;
      } else if (!a && y_[e] < -tol) {
        a = 1;  // penetrating faster than the law allows: MuJoCo would load it
        changed = true;
      }
    }
    tau_ = M_ * qacc_ + c_ - Je_.transpose() * x_;
    for (int i = 6; i < nv; ++i) {
      if (limit_inv_[i] > 0 && std::abs(tau_[i]) * limit_inv_[i] > 1.0 &&
          std::none_of(clamped_.begin(), clamped_.end(), [&](const auto& c) { return c.first == i; })) {
        clamped_.emplace_back(i, tau_[i] > 0 ? 1.0 : -1.0);
        changed = true;
      }
    }
    if (!changed) break;
  }
  active_edges_ = static_cast<int>(std::count(active_.begin(), active_.end(), 1));
  tau_ = M_ * qacc_ + c_ - Je_.transpose() * x_;
  out->joint_torque = tau_;
  out->joint_torque.head<6>().setZero();
  out->root_wrench.setZero();
  if (assist) out->root_wrench = tau_.head<6>();
  out->planned_qacc = qacc_;
  out->planned_contacts = d->ncon;
  out->planned_contact_force.setZero();
  for (int e = 0; e < ne; ++e) out->planned_contact_force += x_[e] * edge_dir_[static_cast<size_t>(e)];
  return {};
}

}  // namespace gaitspace::controllers
