#include "controllers/balance_feedback_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

namespace gaitspace::controllers {

namespace {

double SmoothStep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

Eigen::Matrix3d BodyRotation(const mjData* d, int body) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
}
Eigen::Vector3d BodyPosition(const mjData* d, int body) { return Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body); }

}  // namespace

bool BalanceFeedbackOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  for (double g : {sagittal_position_gain, sagittal_velocity_gain, coronal_position_gain, coronal_velocity_gain,
                   torso_kp, torso_kd}) {
    if (!(g >= 0 && std::isfinite(g))) return fail("BalanceFeedbackOptions: every gain must be >= 0");
  }
  if (!(ramp_s > 0 && std::isfinite(ramp_s))) return fail("BalanceFeedbackOptions.ramp_s must be > 0");
  if (!(max_angle_rad > 0 && max_angle_rad <= std::numbers::pi / 2)) {
    return fail("BalanceFeedbackOptions.max_angle_rad must be in (0, pi/2]");
  }
  return tracker.IsValid(error);
}

BalanceFeedbackController::BalanceFeedbackController(const BalanceFeedbackOptions& options)
    : options_(options), inner_(options.tracker) {}

Status BalanceFeedbackController::Reset(const physics::Humanoid& humanoid, mjModel* m, const mjData* d) {
  std::string why;
  if (!options_.IsValid(&why)) return Error{why};
  if (m->nv < 6 || m->jnt_type[0] != mjJNT_FREE) return Error{"balance feedback needs a free-floating root"};
  root_body_ = m->jnt_bodyid[0];
  side_of_body_.assign(static_cast<size_t>(m->nbody), 0);
  for (int side = 0; side < 2; ++side) {
    for (const physics::SolePoint& p : humanoid.soles[static_cast<size_t>(side)]) {
      if (p.body_id > 0 && p.body_id < m->nbody) side_of_body_[static_cast<size_t>(p.body_id)] = static_cast<char>(1 + side);
    }
    const int ankle = humanoid.topology.feet[static_cast<size_t>(side)].ankle;
    if (ankle < 0) return Error{"balance feedback needs two feet"};
    foot_body_[static_cast<size_t>(side)] = humanoid.joints[static_cast<size_t>(ankle)].body_id;
    hip_body_[static_cast<size_t>(side)] = -1;
    for (size_t j = 0; j < humanoid.joints.size(); ++j) {
      if (humanoid.topology.segment[j] != physics::SegmentClass::kThigh ||
          humanoid.topology.side[j] != static_cast<physics::Side>(side) ||
          humanoid.joints[j].kind != physics::JointKind::kBall) {
        continue;
      }
      hip_body_[static_cast<size_t>(side)] = humanoid.joints[j].body_id;
      hip_qpos_[static_cast<size_t>(side)] = humanoid.joints[j].qpos_address;
      hip_dof_[static_cast<size_t>(side)] = humanoid.joints[j].dof_address;
      break;
    }
    if (hip_body_[static_cast<size_t>(side)] < 0) return Error{"balance feedback needs ball-joint hips"};
  }
  d_ref_.reset(mj_makeData(m));
  if (!d_ref_) return Error{"balance feedback: cannot allocate MuJoCo data"};
  stance_ = -1;
  swing_start_s_ = 0;
  turn_.setZero();
  return inner_.Reset(humanoid, m, d);
}

Status BalanceFeedbackController::Compute(const mjModel* m, const mjData* d, const ReferenceSample& reference,
                                          ControlOutput* out) {
  mju_copy(d_ref_->qpos, reference.qpos.data(), m->nq);
  mj_kinematics(m, d_ref_.get());
  // 1. Stance from MuJoCo's sole contacts.
  bool touching[2] = {false, false};
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    const int body = b1 == 0 ? b2 : (b2 == 0 ? b1 : -1);
    if (body > 0 && side_of_body_[static_cast<size_t>(body)]) touching[side_of_body_[static_cast<size_t>(body)] - 1] = true;
  }
  int stance = stance_;
  if (touching[0] != touching[1]) stance = touching[0] ? 0 : 1;
  if (stance < 0) stance = BodyPosition(d_ref_.get(), foot_body_[0]).z() <= BodyPosition(d_ref_.get(), foot_body_[1]).z() ? 0 : 1;
  if (stance != stance_) swing_start_s_ = reference.time_s;
  stance_ = stance;
  const int swing = 1 - stance;
  const double h = SmoothStep((reference.time_s - swing_start_s_) / options_.ramp_s);

  // 2. Root errors relative to the stance foot, horizontal.
  const Eigen::Vector3d rel = BodyPosition(d, root_body_) - BodyPosition(d, foot_body_[static_cast<size_t>(stance)]);
  const Eigen::Vector3d rel_ref =
      BodyPosition(d_ref_.get(), root_body_) - BodyPosition(d_ref_.get(), foot_body_[static_cast<size_t>(stance)]);
  Eigen::Vector2d dp = (rel - rel_ref).head<2>();
  Eigen::Vector2d dv = Eigen::Vector2d(d->qvel[0], d->qvel[1]) - reference.qvel.head<2>();
  Eigen::Vector2d fwd = reference.qvel.head<2>();
  fwd = fwd.norm() > 1e-6 ? Eigen::Vector2d(fwd.normalized()) : Eigen::Vector2d::UnitX();
  const Eigen::Vector2d lat(-fwd.y(), fwd.x());
  // 3. w = c_d dp + c_v dv per part; turn = h (w x up), clamped.
  const Eigen::Vector2d w =
      fwd * (options_.sagittal_position_gain * dp.dot(fwd) + options_.sagittal_velocity_gain * dv.dot(fwd)) +
      lat * (options_.coronal_position_gain * dp.dot(lat) + options_.coronal_velocity_gain * dv.dot(lat));
  turn_ = h * Eigen::Vector3d(w.x(), w.y(), 0).cross(Eigen::Vector3d::UnitZ());
  if (turn_.norm() > options_.max_angle_rad) turn_ *= options_.max_angle_rad / turn_.norm();

  // The swing thigh's world rotation R_c turned by R_turn: its ball-joint quaternion Q becomes
  // Q (R_c^T R_turn R_c) (MuJoCo: R_c = R_parent B Q).
  modulated_ = reference;
  if (turn_.norm() > 0) {
    const Eigen::Matrix3d Rc = BodyRotation(d_ref_.get(), hip_body_[static_cast<size_t>(swing)]);
    const Eigen::Matrix3d Rt = Eigen::AngleAxisd(turn_.norm(), turn_.normalized()).toRotationMatrix();
    const int a = hip_qpos_[static_cast<size_t>(swing)];
    const Eigen::Quaterniond Q(reference.qpos[a], reference.qpos[a + 1], reference.qpos[a + 2], reference.qpos[a + 3]);
    const Eigen::Quaterniond Qn = (Q * Eigen::Quaterniond(Rc.transpose() * Rt * Rc)).normalized();
    modulated_.qpos[a] = Qn.w();
    modulated_.qpos[a + 1] = Qn.x();
    modulated_.qpos[a + 2] = Qn.y();
    modulated_.qpos[a + 3] = Qn.z();
  }
  // 4. The inner tracker.
  if (Status st = inner_.Compute(m, d, modulated_, out); !st) return st;
  // 5. Torso: T (root frame) to world, -T on the stance thigh in its own frame (a ball joint's
  // generalized force is the torque on its child body in the child's frame).
  if (options_.torso_kp > 0 || options_.torso_kd > 0) {
    Eigen::Matrix<double, 6, 1> e_root;
    {
      Eigen::VectorXd err(m->nv);
      PositionError(m, d->qpos, modulated_.qpos.data(), err.data());
      e_root = err.head<6>();
    }
    const Eigen::Vector3d w_err = modulated_.qvel.segment<3>(3) - Eigen::Map<const Eigen::Vector3d>(d->qvel + 3);
    const Eigen::Vector3d T_root = options_.torso_kp * e_root.tail<3>() + options_.torso_kd * w_err;
    const Eigen::Vector3d T_world = BodyRotation(d, root_body_) * T_root;
    const Eigen::Vector3d tau_hip =
        BodyRotation(d, hip_body_[static_cast<size_t>(stance)]).transpose() * (-T_world);
    out->joint_torque.segment<3>(hip_dof_[static_cast<size_t>(stance)]) += tau_hip;
    out->planned_qacc.resize(0);  // the added torque is outside the tracker's plan
  }
  return {};
}

}  // namespace gaitspace::controllers
