#include "gaitspace/physics/foot_fit.h"

#include <algorithm>
#include <array>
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

// The poses of one foot's joints in every frame of the samples: one forward-kinematics pass for
// all that fitting a foot reads. toe is empty for a foot without a toe joint.
struct FootPoses {
  std::vector<Eigen::Isometry3d> ankle, toe, leaf;
};

FootPoses PosesOf(const motion::Motion& samples, const FootChain& foot) {
  FootPoses out;
  std::vector<Eigen::Isometry3d> X_WJ;
  for (int f = 0; f < samples.clip.num_frames; ++f) {
    motion::ComputeWorldTransforms(samples.skeleton, samples.clip.frame(f), samples.X_WS(), &X_WJ);
    out.ankle.push_back(X_WJ[U(foot.ankle)]);
    if (foot.toe >= 0) out.toe.push_back(X_WJ[U(foot.toe)]);
    out.leaf.push_back(X_WJ[U(foot.leaf)]);
  }
  return out;
}

// The ball of the foot: the toe joint (a rigid foot with one ends there), else the leaf.
const std::vector<Eigen::Isometry3d>& Ball(const FootPoses& poses, const FootChain& foot) {
  return foot.toe >= 0 ? poses.toe : poses.leaf;
}

// FlatStanceFrame on the poses; `front` holds the toe's poses or the leaf's (a rigid foot).
int FlatFrame(const FootPoses& poses, const std::vector<Eigen::Isometry3d>& front, double stature_m,
              double frame_time) {
  const int n = static_cast<int>(poses.ankle.size());
  std::vector<double> z_A(U(n)), z_F(U(n));
  int lowest = 0;
  for (int f = 0; f < n; ++f) {
    z_A[U(f)] = poses.ankle[U(f)].translation().z();
    z_F[U(f)] = front[U(f)].translation().z();
    if (z_A[U(f)] + z_F[U(f)] < z_A[U(lowest)] + z_F[U(lowest)]) lowest = f;
  }
  // The floor normal (world Z) in the ankle body's frame.
  auto up_A = [&](int f) -> Eigen::Vector3d { return poses.ankle[U(f)].linear().transpose() * Eigen::Vector3d::UnitZ(); };
  // Foot flat: ankle and front joint both near their own low levels and both still.
  const double low_A = Percentile(z_A, 0.05), low_F = Percentile(z_F, 0.05), band = kFlatBand * stature_m;
  const double still = kFlatSpeed * stature_m * frame_time;  // per frame
  auto moved = [&](const std::vector<Eigen::Isometry3d>& X, int f, int g) {
    return (X[U(g)].translation() - X[U(f)].translation()).head<2>().norm();
  };
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<int> flat;
  for (int f = 0; f < n; ++f) {
    const int g = f + 1 < n ? f + 1 : f - 1;
    if (g < 0 || z_A[U(f)] > low_A + band || z_F[U(f)] > low_F + band) continue;
    if (moved(poses.ankle, f, g) > still || moved(front, f, g) > still) continue;
    flat.push_back(f);
    mean += up_A(f);
  }
  if (flat.empty() || mean.norm() < 1e-9) return lowest;
  mean.normalize();
  // The flat frame whose foot is oriented most like the mean of them all.
  int best = flat.front();
  for (int f : flat) {
    if (up_A(f).dot(mean) > up_A(best).dot(mean)) best = f;
  }
  return best;
}

// ToeBendRangeDeg on the poses of a foot with a toe joint.
double ToeBendRange(const FootPoses& poses) {
  std::vector<Eigen::Matrix3d> bend;  // the toe's rotation in the foot's frame, per frame
  for (size_t f = 0; f < poses.toe.size(); ++f) bend.push_back(poses.ankle[f].linear().transpose() * poses.toe[f].linear());
  if (bend.empty()) return 0.0;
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

// Depth of the soles below floor_z in the samples: the kDepthPercentile of the per-frame deepest
// corner (0 where none is below).
double SoleDepth(const FootPoses& poses, const FootChain& foot, const FootFit& fit, double floor_z) {
  std::vector<double> depth;
  for (size_t f = 0; f < poses.ankle.size(); ++f) {
    double z_min = std::numeric_limits<double>::infinity();
    for (const SoleBox& box : fit.boxes) {
      const Eigen::Isometry3d& X_WB = box.joint == foot.ankle ? poses.ankle[f] : poses.toe[f];
      z_min = std::min(z_min, (X_WB * box.BottomCorners()).row(2).minCoeff());
    }
    depth.push_back(std::max(0.0, floor_z - z_min));
  }
  return Percentile(depth, kDepthPercentile);
}

// The soles of one foot fitted in `stance_frame`; `rigid`: one box, even with a toe joint.
FootFit FitBoxes(const FootPoses& poses, const FootChain& foot_chain, bool rigid, int stance_frame,
                 const Eigen::Vector3d& forward_W, double floor_z, double stature_m) {
  FootChain foot = foot_chain;
  if (rigid) foot.toe = -1;
  const std::vector<Eigen::Isometry3d>& front = Ball(poses, foot_chain);
  FootFit fit;
  fit.stance_frame = stance_frame;
  const size_t k = U(fit.stance_frame);
  const Eigen::Vector3d p_A = poses.ankle[k].translation();
  const Eigen::Vector3d p_F = front[k].translation();
  const Eigen::Vector3d p_L = poses.leaf[k].translation();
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
  const double leaf = foot_chain.toe >= 0 && foot.toe < 0 ? (poses.toe[k].translation() - p_A).dot(d)
                                                          : (p_L - p_A).dot(d);
  const double tip = foot.toe >= 0 ? std::max({leaf, kToeTipForward * foot_length, s_front + 0.02})
                                   : std::max(leaf, kBallForward * foot_length);
  fit.footprint_m = tip - heel;
  const double half_width = 0.5 * (kFootWidth / kFootLength) * fit.footprint_m;

  auto add = [&](int joint, double s0, double s1, double z_top) {
    z_top = std::max(z_top, z_sole + kMinBoxHeight);
    SoleBox box;
    box.joint = joint;
    const Eigen::Isometry3d& X_WB = joint == foot.ankle ? poses.ankle[k] : poses.toe[k];
    box.X_BG = X_WB.inverse() * BoxInWorld(p_A, d, s0, s1, z_sole, z_top);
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

// One foot fitted both ways where its toes bend; `excess` = how much deeper the toe boxes dig
// than the rigid sole (0 where only the rigid fit applies).
struct FootChoice {
  FootFit toes, rigid;
  bool bends = false;
  double excess = 0.0;
};

FootChoice FitBothWays(const motion::Motion& samples, const FootChain& foot_chain, const Eigen::Vector3d& forward_W,
                       double floor_z, double stature_m) {
  const FootPoses poses = PosesOf(samples, foot_chain);
  const int k = FlatFrame(poses, Ball(poses, foot_chain), stature_m, samples.clip.frame_time);
  FootChoice c;
  c.rigid = FitBoxes(poses, foot_chain, true, k, forward_W, floor_z, stature_m);
  // Toes the data never bends are part of a rigid foot (CMU-style rigs carry a toe joint they
  // do not animate): one box to the ball, or the toe box would dig in as the heel rises.
  c.bends = foot_chain.toe >= 0 && ToeBendRange(poses) >= kRigidToeDeg;
  if (!c.bends) return c;
  // Toes that bend, but not with the floor (a toe solved from noisy markers stays straight as
  // the heel rises, or rotates down through the floor): the rigid foot the data supports.
  c.toes = FitBoxes(poses, foot_chain, false, k, forward_W, floor_z, stature_m);
  c.excess = SoleDepth(poses, foot_chain, c.toes, floor_z) - SoleDepth(poses, foot_chain, c.rigid, floor_z);
  return c;
}

}  // namespace

int FlatStanceFrame(const motion::Motion& samples, const FootChain& foot, double stature_m) {
  const FootPoses poses = PosesOf(samples, foot);
  return FlatFrame(poses, Ball(poses, foot), stature_m, samples.clip.frame_time);
}

double ToeBendRangeDeg(const motion::Motion& samples, const FootChain& foot) {
  return foot.toe < 0 ? 0.0 : ToeBendRange(PosesOf(samples, foot));
}

FootFit FitFoot(const motion::Motion& samples, const FootChain& foot_chain, const Eigen::Vector3d& forward_W,
                double floor_z, double stature_m) {
  const FootChoice c = FitBothWays(samples, foot_chain, forward_W, floor_z, stature_m);
  return c.bends && c.excess <= kToeDepthMargin * stature_m ? c.toes : c.rigid;
}

std::array<FootFit, 2> FitFeet(const motion::Motion& samples, const std::array<FootChain, 2>& feet,
                               const Eigen::Vector3d& forward_W, double floor_z, double stature_m) {
  std::array<FootChoice, 2> c;
  double excess = 0.0;
  int bending = 0;
  for (size_t k = 0; k < 2; ++k) {
    c[k] = FitBothWays(samples, feet[k], forward_W, floor_z, stature_m);
    if (c[k].bends) excess += c[k].excess, ++bending;
  }
  // One rig, one kind of foot: the toes' excess depth judged over the feet whose toes bend.
  const bool toes = bending > 0 && excess / bending <= kToeDepthMargin * stature_m;
  std::array<FootFit, 2> out;
  for (size_t k = 0; k < 2; ++k) out[k] = c[k].bends && toes ? c[k].toes : c[k].rigid;
  return out;
}

}  // namespace gaitspace::physics
