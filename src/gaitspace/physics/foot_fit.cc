#include "gaitspace/physics/foot_fit.h"

#include <algorithm>
#include <limits>

#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::physics {

Eigen::Matrix<double, 3, 4> SoleBox::BottomCorners() const {
  Eigen::Matrix<double, 3, 4> c;
  const Eigen::Vector3d& h = half_size;
  c.col(0) = X_BG * Eigen::Vector3d(-h.x(), -h.y(), -h.z());
  c.col(1) = X_BG * Eigen::Vector3d(h.x(), -h.y(), -h.z());
  c.col(2) = X_BG * Eigen::Vector3d(h.x(), h.y(), -h.z());
  c.col(3) = X_BG * Eigen::Vector3d(-h.x(), h.y(), -h.z());
  return c;
}

namespace {

size_t U(int i) { return static_cast<size_t>(i); }

// A horizontal box on the floor from s0 to s1 along d (measured from `origin`), up to z_top.
Eigen::Isometry3d BoxInWorld(const Eigen::Vector3d& origin, const Eigen::Vector3d& d, double s0, double s1,
                             double floor_z, double z_top) {
  Eigen::Matrix3d R;
  R.col(0) = d;
  R.col(1) = Eigen::Vector3d::UnitZ().cross(d);
  R.col(2) = Eigen::Vector3d::UnitZ();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  Eigen::Vector3d c = origin + d * (0.5 * (s0 + s1));
  c.z() = 0.5 * (floor_z + z_top);
  X.translation() = c;
  return X;
}

}  // namespace

FootFit FitFoot(const motion::Motion& samples, const FootChain& foot, const Eigen::Vector3d& forward_W,
                double floor_z, double stature_m) {
  const motion::Skeleton& sk = samples.skeleton;
  const int front = foot.toe >= 0 ? foot.toe : foot.leaf;
  FootFit fit;
  double best = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Isometry3d> X_WJ;
  for (int f = 0; f < samples.clip.num_frames; ++f) {
    motion::ComputeWorldTransforms(sk, samples.clip.frame(f), samples.X_WS(), &X_WJ);
    const double score = X_WJ[U(foot.ankle)].translation().z() + X_WJ[U(front)].translation().z();
    if (score < best) {
      best = score;
      fit.stance_frame = f;
    }
  }
  motion::ComputeWorldTransforms(sk, samples.clip.frame(fit.stance_frame), samples.X_WS(), &X_WJ);
  const Eigen::Vector3d p_A = X_WJ[U(foot.ankle)].translation();
  const Eigen::Vector3d p_F = X_WJ[U(front)].translation();
  const Eigen::Vector3d p_L = X_WJ[U(foot.leaf)].translation();
  Eigen::Vector3d d = p_F - p_A;
  d.z() = 0.0;
  d = d.norm() > 1e-3 ? d.normalized() : forward_W;

  const double z_low = std::min(p_A.z(), p_F.z());
  const double z_sole = std::clamp(floor_z, z_low - kMaxSoleDepth * stature_m, z_low - kMinSoleDepth);
  const double foot_length = kFootLength * stature_m;
  const double heel = -kHeelBack * foot_length;
  const double s_front = (p_F - p_A).dot(d);
  // A one-segment foot is rigid: its box ends at the ball of the foot, where a real foot bends
  // at push-off (a box reaching the toe tip would dig into the floor as the heel rises).
  const double tip = foot.toe >= 0 ? std::max({(p_L - p_A).dot(d), kToeTipForward * foot_length, s_front + 0.02})
                                   : std::max((p_L - p_A).dot(d), kBallForward * foot_length);
  fit.footprint_m = tip - heel;
  const double half_width = 0.5 * (kFootWidth / kFootLength) * fit.footprint_m;

  auto add = [&](int joint, double s0, double s1, double z_top) {
    z_top = std::max(z_top, z_sole + kMinBoxHeight);
    SoleBox box;
    box.joint = joint;
    box.X_BG = X_WJ[U(joint)].inverse() * BoxInWorld(p_A, d, s0, s1, z_sole, z_top);
    box.half_size = Eigen::Vector3d(0.5 * (s1 - s0), half_width, 0.5 * (z_top - z_sole));
    fit.boxes.push_back(box);
  };
  if (foot.toe >= 0) {
    add(foot.ankle, heel, s_front, p_A.z());
    add(foot.toe, s_front, tip, p_F.z());
  } else {
    add(foot.ankle, heel, tip, p_A.z());
  }
  return fit;
}

}  // namespace gaitspace::physics
