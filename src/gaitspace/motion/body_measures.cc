#include "gaitspace/motion/body_measures.h"

#include <algorithm>
#include <cmath>

#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::motion {

namespace {

constexpr double kHipHeightOverStature = 0.530;  // Drillis, Contini & Bluestein 1964

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

int CommonAncestor(const Skeleton& sk, int a, int b) {
  while (a != b) {
    if (a > b) {
      a = sk.joint(a).parent;
    } else {
      b = sk.joint(b).parent;
    }
    if (a < 0 || b < 0) return -1;
  }
  return a;
}

// The joint with position channels that move across the clip by more than 1 % of the body
// hanging below it (its subtree's chain length: a walk held in place still bounces by a few
// per cent of it, however far from the origin it stands), the largest subtree among them;
// without one, the root with the largest subtree.
int BodyRoot(const BvhDocument& doc, int sample_frames) {
  const Skeleton& sk = doc.skeleton;
  const int n = sk.num_joints();
  std::vector<int> subtree(static_cast<size_t>(n), 1);
  std::vector<double> below(static_cast<size_t>(n), 0.0);  // longest chain of offsets below the joint
  for (int i = n - 1; i > 0; --i) {
    const int parent = sk.joint(i).parent;
    if (parent < 0) continue;
    subtree[static_cast<size_t>(parent)] += subtree[static_cast<size_t>(i)];
    below[static_cast<size_t>(parent)] =
        std::max(below[static_cast<size_t>(parent)], sk.joint(i).offset.norm() + below[static_cast<size_t>(i)]);
  }
  int best = -1;
  for (int i = 0; i < n; ++i) {
    const Joint& j = sk.joint(i);
    bool moving = false;
    for (size_t k = 0; k < j.channels.size() && sample_frames > 1; ++k) {
      if (IsRotation(j.channels[k])) continue;
      const int col = j.first_channel + static_cast<int>(k);
      double lo = INFINITY, hi = -INFINITY;
      for (int f = 0; f < doc.clip.num_frames; ++f) {
        lo = std::min(lo, doc.clip.at(f, col));
        hi = std::max(hi, doc.clip.at(f, col));
      }
      if (hi - lo > 0.01 * below[static_cast<size_t>(i)]) moving = true;
    }
    if (moving && (best < 0 || subtree[static_cast<size_t>(i)] > subtree[static_cast<size_t>(best)])) best = i;
  }
  if (best >= 0) return best;
  for (int i = 0; i < n; ++i) {
    if (sk.joint(i).parent < 0 && (best < 0 || subtree[static_cast<size_t>(i)] > subtree[static_cast<size_t>(best)])) best = i;
  }
  return best;
}

}  // namespace

BodyMeasures MeasureBody(const BvhDocument& doc, const Eigen::Isometry3d& X_WS, int max_frames) {
  const Skeleton& sk = doc.skeleton;
  const int n = sk.num_joints();
  BodyMeasures m;

  std::vector<double> rest(static_cast<size_t>(sk.num_channels()), 0.0);
  std::vector<Eigen::Matrix3Xd> poses;
  const int frames = doc.clip.num_frames;
  if (frames == 0) {
    // Rest pose: position channels hold the offsets.
    for (const Joint& j : sk.joints()) {
      for (size_t k = 0; k < j.channels.size(); ++k) {
        if (!IsRotation(j.channels[k])) {
          rest[static_cast<size_t>(j.first_channel) + k] = j.offset[ChannelAxis(j.channels[k])];
        }
      }
    }
    poses.emplace_back();
    ComputeWorldPositions(sk, rest, X_WS, &poses.back());
  } else {
    const int used = std::min(frames, max_frames);
    for (int u = 0; u < used; ++u) {
      const int f = used == 1 ? 0 : static_cast<int>(static_cast<long long>(u) * (frames - 1) / (used - 1));
      poses.emplace_back();
      ComputeWorldPositions(sk, doc.clip.frame(f), X_WS, &poses.back());
    }
  }
  m.frames_used = static_cast<int>(poses.size());

  // The body is the subtree of the joint that carries the root motion: some rigs hang the
  // skeleton under a static node (the shared clips' joint_Root stays at the origin while Hips
  // walks away), which must not count as part of the body.
  m.body_root = BodyRoot(doc, poses.size() > 1 ? static_cast<int>(poses.size()) : 0);
  std::vector<bool> in_body(static_cast<size_t>(n), false);
  for (int i = 0; i < n; ++i) {
    const int parent = sk.joint(i).parent;
    in_body[static_cast<size_t>(i)] = i == m.body_root || (parent >= 0 && in_body[static_cast<size_t>(parent)]);
  }

  std::vector<double> lowest, spread;
  for (const Eigen::Matrix3Xd& p : poses) {
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; ++i) {
      if (!in_body[static_cast<size_t>(i)]) continue;
      lo = std::min(lo, p(2, i));
      hi = std::max(hi, p(2, i));
    }
    lowest.push_back(lo);
    spread.push_back(hi - lo);
  }
  m.floor_height = Quantile(lowest, 0.02);
  m.vertical_spread = Quantile(spread, 0.5);
  m.standing_height = m.vertical_spread;

  // Mean height of every leaf.
  std::vector<bool> has_child(static_cast<size_t>(n), false);
  for (const Joint& j : sk.joints()) {
    if (j.parent >= 0) has_child[static_cast<size_t>(j.parent)] = true;
  }
  std::vector<std::pair<double, int>> leaves;
  for (int i = 0; i < n; ++i) {
    if (has_child[static_cast<size_t>(i)] || !in_body[static_cast<size_t>(i)]) continue;
    double z = 0.0;
    for (const Eigen::Matrix3Xd& p : poses) z += p(2, i);
    leaves.emplace_back(z / static_cast<double>(poses.size()) - m.floor_height, i);
  }
  if (leaves.size() < 2) return m;
  std::sort(leaves.begin(), leaves.end());

  // The second foot is the lowest other leaf whose common ancestor with the first is well above
  // the floor (a heel and a toe of one foot meet at the ankle, the two feet at the pelvis).
  auto mean_height = [&](int joint) {
    double z = 0.0;
    for (const Eigen::Matrix3Xd& p : poses) z += p(2, joint);
    return z / static_cast<double>(poses.size()) - m.floor_height;
  };
  const int a = leaves[0].second;
  for (size_t k = 1; k < leaves.size(); ++k) {
    const int lca = CommonAncestor(sk, a, leaves[k].second);
    if (lca < 0) continue;
    if (mean_height(lca) < 0.25 * m.vertical_spread) continue;
    m.pelvis = lca;
    m.feet = {a, leaves[k].second};
    break;
  }
  if (m.pelvis < 0) return m;
  std::vector<double> pelvis;
  for (const Eigen::Matrix3Xd& p : poses) pelvis.push_back(p(2, m.pelvis) - m.floor_height);
  m.pelvis_height = Quantile(pelvis, 0.5);
  m.standing_height = m.pelvis_height / kHipHeightOverStature;
  return m;
}

}  // namespace gaitspace::motion
