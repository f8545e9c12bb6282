#include "gaitspace/physics/foot_fit.h"

#include <algorithm>
#include <cmath>
#include <numbers>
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

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = v.begin() + static_cast<std::ptrdiff_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), k, v.end());
  return *k;
}

}  // namespace

int FlatStanceFrame(const motion::Motion& samples, const FootChain& foot, double stature_m) {
  const motion::Skeleton& sk = samples.skeleton;
  const int front = foot.toe >= 0 ? foot.toe : foot.leaf;
  const int n = samples.clip.num_frames;
  std::vector<Eigen::Isometry3d> X_WJ;
  std::vector<Eigen::Vector3d> p_A(U(n)), p_F(U(n));
  std::vector<Eigen::Vector3d> up_A(U(n));  // the floor normal (world Z) in the ankle body's frame
  std::vector<double> z_A(U(n)), z_F(U(n));
  int lowest = 0;
  for (int f = 0; f < n; ++f) {
    motion::ComputeWorldTransforms(sk, samples.clip.frame(f), samples.X_WS(), &X_WJ);
    p_A[U(f)] = X_WJ[U(foot.ankle)].translation();
    p_F[U(f)] = X_WJ[U(front)].translation();
    up_A[U(f)] = X_WJ[U(foot.ankle)].linear().transpose() * Eigen::Vector3d::UnitZ();
    z_A[U(f)] = p_A[U(f)].z();
    z_F[U(f)] = p_F[U(f)].z();
    if (z_A[U(f)] + z_F[U(f)] < z_A[U(lowest)] + z_F[U(lowest)]) lowest = f;
  }
  // Foot flat: ankle and front joint both near their own low levels and both still.
  const double low_A = Percentile(z_A, 0.05), low_F = Percentile(z_F, 0.05), band = kFlatBand * stature_m;
  const double still = kFlatSpeed * stature_m * samples.clip.frame_time;  // per frame
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<int> flat;
  for (int f = 0; f < n; ++f) {
    const int g = f + 1 < n ? f + 1 : f - 1;
    if (g < 0 || z_A[U(f)] > low_A + band || z_F[U(f)] > low_F + band) continue;
    if ((p_A[U(g)] - p_A[U(f)]).head<2>().norm() > still || (p_F[U(g)] - p_F[U(f)]).head<2>().norm() > still) continue;
    flat.push_back(f);
    mean += up_A[U(f)];
  }
  if (flat.empty() || mean.norm() < 1e-9) return lowest;
  mean.normalize();
  // The flat frame whose foot is oriented most like the mean of them all.
  int best = flat.front();
  for (int f : flat) {
    if (up_A[U(f)].dot(mean) > up_A[U(best)].dot(mean)) best = f;
  }
  return best;
}

double ToeBendRangeDeg(const motion::Motion& samples, const FootChain& foot) {
  if (foot.toe < 0) return 0.0;
  std::vector<Eigen::Isometry3d> X_WJ;
  std::vector<Eigen::Matrix3d> bend;  // the toe's rotation in the foot's frame, per frame
  for (int f = 0; f < samples.clip.num_frames; ++f) {
    motion::ComputeWorldTransforms(samples.skeleton, samples.clip.frame(f), samples.X_WS(), &X_WJ);
    bend.push_back(X_WJ[U(foot.ankle)].linear().transpose() * X_WJ[U(foot.toe)].linear());
  }
  // The spread of those rotations (the largest angle between two of them, from the one
  // farthest from the first frame's): the toes' bending, or their jitter.
  auto angle = [](const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) { return Eigen::AngleAxisd(a.transpose() * b).angle(); };
  size_t far = 0;
  for (size_t i = 0; i < bend.size(); ++i) {
    if (angle(bend.front(), bend[i]) > angle(bend.front(), bend[far])) far = i;
  }
  double spread = 0.0;
  for (const Eigen::Matrix3d& R : bend) spread = std::max(spread, angle(bend[far], R));
  return spread * 180.0 / std::numbers::pi;
}

FootFit FitFoot(const motion::Motion& samples, const FootChain& foot_chain, const Eigen::Vector3d& forward_W,
                double floor_z, double stature_m) {
  const motion::Skeleton& sk = samples.skeleton;
  // Toes the data never bends are part of a rigid foot (CMU-style rigs carry a toe joint they
  // do not animate): one box to the ball, or the toe box would dig in as the heel rises.
  FootChain foot = foot_chain;
  if (foot.toe >= 0 && ToeBendRangeDeg(samples, foot) < kRigidToeDeg) foot.toe = -1;
  const int front = foot.toe >= 0 ? foot.toe : foot.leaf;
  FootFit fit;
  fit.stance_frame = FlatStanceFrame(samples, foot, stature_m);
  std::vector<Eigen::Isometry3d> X_WJ;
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
  // A toe joint that never bends sits at the ball: the rigid foot ends there, not at its leaf.
  const double leaf = foot_chain.toe >= 0 && foot.toe < 0 ? (X_WJ[U(foot_chain.toe)].translation() - p_A).dot(d)
                                                          : (p_L - p_A).dot(d);
  const double tip = foot.toe >= 0 ? std::max({leaf, kToeTipForward * foot_length, s_front + 0.02})
                                   : std::max(leaf, kBallForward * foot_length);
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
