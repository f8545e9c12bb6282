#include "controllers/whole_body_controller.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace gaitspace::controllers {

bool WholeBodyOptions::IsValid(std::string* error) const {
  if (!gains.IsValid(error)) return false;
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(residual_weight > 0 && std::isfinite(residual_weight))) return fail("WholeBodyOptions.residual_weight must be > 0");
  if (!(inertia_floor > 0 && std::isfinite(inertia_floor))) return fail("WholeBodyOptions.inertia_floor must be > 0");
  if (!(contact_weight >= 0 && std::isfinite(contact_weight))) return fail("WholeBodyOptions.contact_weight must be >= 0");
  if (!(contact_damping >= 0 && std::isfinite(contact_damping))) {
    return fail("WholeBodyOptions.contact_damping must be >= 0");
  }
  if (!(regularization >= 0 && std::isfinite(regularization))) return fail("WholeBodyOptions.regularization must be >= 0");
  return true;
}

Status WholeBodyController::Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) {
  (void)d;
  std::string why;
  if (!options_.IsValid(&why)) return Error{why};
  if (m->nv < 6 || m->jnt_type[0] != mjJNT_FREE) return Error{"whole-body tracking needs a free-floating root"};
  is_sole_body_.assign(static_cast<size_t>(m->nbody), 0);
  for (const auto& sole : humanoid.soles) {
    for (const physics::SolePoint& p : sole) {
      if (p.body_id > 0 && p.body_id < m->nbody) is_sole_body_[static_cast<size_t>(p.body_id)] = 1;
    }
  }
  physics::NnlsOptions no;
  no.regularization = options_.regularization;
  no.warm_start = true;  // consecutive steps give similar problems; same answer as a cold start
  solver_.set_options(no);
  solver_.ForgetWarmStart();
  return {};
}

Status WholeBodyController::Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference,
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
  c_ = Eigen::Map<const Eigen::VectorXd>(d->qfrc_bias, nv) - Eigen::Map<const Eigen::VectorXd>(d->qfrc_passive, nv);
  w_inv_ = M_.diagonal().cwiseMax(options_.inertia_floor).cwiseInverse();

  // Root-row elimination of qacc (header, step 3).
  const auto Mr = M_.topRows<6>();
  const Eigen::MatrixXd X = w_inv_.asDiagonal() * Mr.transpose();  // (nv x 6)
  const Eigen::Matrix<double, 6, 6> S = Mr * X;
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(S);
  if (llt.info() != Eigen::Success) return Error{"whole-body tracking: singular root inertia"};
  P_ = X * llt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  const Eigen::Matrix<double, 6, 6> Linv =
      llt.matrixL().solve(Eigen::Matrix<double, 6, 6>::Identity());
  const Eigen::Matrix<double, 6, 1> b = Mr * a_des_ + c_.head<6>();

  // Sole contacts MuJoCo has.
  edges_.clear();
  std::vector<int> foot_of;
  std::vector<const mjContact*> cons;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    int foot = -1;
    if (b1 == 0 && is_sole_body_[static_cast<size_t>(b2)]) foot = b2;
    if (b2 == 0 && is_sole_body_[static_cast<size_t>(b1)]) foot = b1;
    if (foot < 0) continue;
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

  // The least-squares problem over z = [x; r].
  const bool assist = options_.assist;
  const int nz = nb + (assist ? 6 : 0);
  const bool contact_rows = options_.contact_weight > 0 && k > 0;
  const int rows = 6 + (assist ? 6 : 0) + (contact_rows ? 3 * k : 0);
  A_ls_.setZero(rows, nz);
  b_ls_.setZero(rows);
  // Tracking: L^-1 (A x + r - b).
  A_ls_.topLeftCorner(6, nb) = Linv * A;
  b_ls_.head<6>() = Linv * b;
  int row = 6;
  if (assist) {
    A_ls_.block(0, nb, 6, 6) = Linv;
    A_ls_.block(row, nb, 6, 6) = std::sqrt(options_.residual_weight) * Linv;
    row += 6;
  }
  if (contact_rows) {
    // J qacc + k_c v_c = J a_des - J P b + J P A x + J P r + k_c v_c -> 0.
    const double w = options_.contact_weight;
    const Eigen::MatrixXd JP = Jc_ * P_;  // (3k x 6)
    A_ls_.block(row, 0, 3 * k, nb) = w * JP * A;
    if (assist) A_ls_.block(row, nb, 3 * k, 6) = w * JP;
    b_ls_.segment(row, 3 * k) = -w * (Jc_ * a_des_ - JP * b + options_.contact_damping * vc_);
    row += 3 * k;
  }
  if (Status st = solver_.Solve(A_ls_, b_ls_, nb, &z_, &summary_); !st) {
    return Error{"whole-body tracking: " + st.error()};
  }
  Eigen::Matrix<double, 6, 1> r = Eigen::Matrix<double, 6, 1>::Zero();
  if (assist) r = z_.tail<6>();
  const Eigen::VectorXd x = z_.head(nb);
  const Eigen::Matrix<double, 6, 1> e = b - A * x - r;
  qacc_ = a_des_ - P_ * e;
  tau_ = M_ * qacc_ + c_ - G_ * x;
  out->joint_torque = tau_;
  out->joint_torque.head<6>().setZero();
  out->root_wrench = r;
  out->planned_contacts = k;
  out->planned_contact_force.setZero();
  for (int c = 0; c < k; ++c) out->planned_contact_force += edges_[static_cast<size_t>(c)] * x.segment<4>(4 * c);
  return {};
}

}  // namespace gaitspace::controllers
