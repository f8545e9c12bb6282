#include "gaitspace/physics/body_topology.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::physics {

namespace {

using motion::Skeleton;

size_t U(int i) { return static_cast<size_t>(i); }

// Nodes from `from` (an ancestor) down to `to`, both included; empty if not an ancestor.
std::vector<int> PathDown(const Skeleton& sk, int from, int to) {
  std::vector<int> up;
  for (int j = to; j >= 0; j = sk.joint(j).parent) {
    up.push_back(j);
    if (j == from) {
      std::reverse(up.begin(), up.end());
      return up;
    }
  }
  return {};
}

// Index i >= 1 maximising len[path[i+1]] + len[path[i+2]] (bones i and i+1) with path[i+1]
// a joint; with `need_third_joint`, path[i+2] must be a joint too. -1 if none.
int LongestBonePair(const Skeleton& sk, const std::vector<int>& path, const std::vector<double>& len,
                    bool need_third_joint) {
  int best = -1;
  double best_len = -1.0;
  for (size_t i = 1; i + 2 < path.size(); ++i) {
    if (sk.joint(path[i + 1]).end_site) continue;
    if (need_third_joint && sk.joint(path[i + 2]).end_site) continue;
    const double l = len[U(path[i + 1])] + len[U(path[i + 2])];
    if (l > best_len + 1e-9) {
      best_len = l;
      best = static_cast<int>(i);
    }
  }
  return best;
}

struct Assigner {
  std::vector<bool> done;
  BodyTopology* t;
  void Set(int j, SegmentClass s, Side side, JointClass c) {
    t->segment[U(j)] = s;
    t->side[U(j)] = side;
    t->joint_class[U(j)] = c;
    done[U(j)] = true;
  }
};

// ClassifyBody's phases (in the order of the header's rule), sharing what each finds.
class BodyClassifier {
 public:
  BodyClassifier(const motion::Motion& samples, const motion::BodyMeasures& bm, BodyTopology* t)
      : samples(samples), sk(samples.skeleton), n(samples.skeleton.num_joints()), bm(bm), t(*t),
        a{std::vector<bool>(U(n), false), t} {}

  Status Run() {
    MeasurePositions();
    if (Status st = FindLegs(); !st) return st;
    if (Status st = OrientAndSideLegs(); !st) return st;
    if (Status st = FindTrunk(); !st) return st;
    if (Status st = FindArms(); !st) return st;
    ClassifySpineAndRest();
    return Status::Ok();
  }

 private:
  struct Leg {
    std::vector<int> path;
    int thigh_index = -1;
    FootChain foot;
  };

  void MeasurePositions() {
    // World positions over up to 64 evenly spaced frames; bone lengths from the first.
    const int frames = samples.clip.num_frames;
    const int used = std::min(frames, 64);
    p_W.resize(U(used));
    mean = Eigen::Matrix3Xd::Zero(3, n);
    for (int u = 0; u < used; ++u) {
      const int f = used == 1 ? 0 : static_cast<int>(static_cast<long long>(u) * (frames - 1) / (used - 1));
      motion::ComputeWorldPositions(sk, samples.clip.frame(f), samples.X_WS(), &p_W[U(u)]);
      mean += p_W[U(u)] / used;
    }
    len.assign(U(n), 0.0);
    for (int j = 0; j < n; ++j) {
      if (sk.joint(j).parent >= 0) len[U(j)] = (p_W[0].col(j) - p_W[0].col(sk.joint(j).parent)).norm();
    }
    children.resize(U(n));
    for (int j = 0; j < n; ++j) {
      if (sk.joint(j).parent >= 0) children[U(sk.joint(j).parent)].push_back(j);
    }
  }

  Status FindLegs() {
    // Legs.
    for (int k = 0; k < 2; ++k) {
      Leg& leg = legs[U(k)];
      leg.path = PathDown(sk, t.pelvis, bm.feet[U(k)]);
      leg.thigh_index = LongestBonePair(sk, leg.path, len, /*need_third_joint=*/true);
      if (leg.thigh_index < 0) {
        return Error{"ClassifyBody: the leg ending at '" + sk.joint(bm.feet[U(k)]).name +
                     "' is too short for thigh, shank and foot"};
      }
      const size_t i = U(leg.thigh_index);
      leg.foot.ankle = leg.path[i + 2];
      leg.foot.leaf = leg.path.back();
      if (i + 3 < leg.path.size() && !sk.joint(leg.path[i + 3]).end_site) leg.foot.toe = leg.path[i + 3];
    }
    return Status::Ok();
  }

  Status OrientAndSideLegs() {
    // Forward and left from the feet.
    Eigen::Vector3d fwd = Eigen::Vector3d::Zero();
    for (const Leg& leg : legs) {
      const int tip = leg.foot.toe >= 0 ? leg.foot.toe : leg.foot.leaf;
      for (const Eigen::Matrix3Xd& p : p_W) fwd += p.col(tip) - p.col(leg.foot.ankle);
    }
    fwd.z() = 0.0;
    // Feet that end at the ankle (a zero-length End Site) point nowhere: the knees do, since a
    // knee flexes only forward of the line from hip to ankle.
    if (fwd.norm() < 1e-3 * static_cast<double>(p_W.size())) {  // under a millimetre per frame
      fwd.setZero();
      for (const Leg& leg : legs) {
        const size_t i = U(leg.thigh_index);
        for (const Eigen::Matrix3Xd& p : p_W) {
          fwd += p.col(leg.path[i + 1]) - 0.5 * (p.col(leg.path[i]) + p.col(leg.path[i + 2]));
        }
      }
      fwd.z() = 0.0;
    }
    if (fwd.norm() < 1e-9) return Error{"ClassifyBody: neither the feet nor the knees give a forward direction"};
    t.forward_W = fwd.normalized();
    left_W = Eigen::Vector3d::UnitZ().cross(t.forward_W);
    if (lateral(legs[0].foot.ankle, legs[1].foot.ankle) < 0) std::swap(legs[0], legs[1]);
    for (int k = 0; k < 2; ++k) {
      const Leg& leg = legs[U(k)];
      const Side side = static_cast<Side>(k);
      const size_t i = U(leg.thigh_index);
      for (size_t q = 1; q < i; ++q) a.Set(leg.path[q], SegmentClass::kLowerTrunk, side, JointClass::kHip);
      a.Set(leg.path[i], SegmentClass::kThigh, side, JointClass::kHip);
      a.Set(leg.path[i + 1], SegmentClass::kShank, side, JointClass::kKnee);
      a.Set(leg.path[i + 2], SegmentClass::kFoot, side, JointClass::kAnkle);
      for (size_t q = i + 3; q < leg.path.size(); ++q) a.Set(leg.path[q], SegmentClass::kFoot, side, JointClass::kToe);
      t.feet[U(k)] = leg.foot;
    }
    return Status::Ok();
  }

  Status FindTrunk() {
    // Trunk path to the highest leaf outside the legs.
    in_leg.assign(U(n), false);
    for (int j = 0; j < n; ++j) {
      const int p = sk.joint(j).parent;
      in_leg[U(j)] = (p >= 0 && in_leg[U(p)]) || j == legs[0].path[1] || j == legs[1].path[1];
    }
    int head_leaf = -1;
    for (int j = 0; j < n; ++j) {
      if (!t.in_body[U(j)] || in_leg[U(j)] || !children[U(j)].empty() || j == t.body_root) continue;
      if (head_leaf < 0 || mean(2, j) > mean(2, head_leaf)) head_leaf = j;
    }
    if (head_leaf < 0) return Error{"ClassifyBody: found no trunk above the pelvis"};
    spine = PathDown(sk, t.body_root, head_leaf);
    on_spine.assign(U(n), false);
    for (int j : spine) on_spine[U(j)] = true;
    return Status::Ok();
  }

  Status FindArms() {
    // Arms: the two branches off the spine reaching farthest.
    std::vector<double> reach(U(n), 0.0);  // longest bone path from j down to a leaf
    std::vector<int> deepest(U(n));
    for (int j = n - 1; j >= 0; --j) {
      deepest[U(j)] = j;
      for (int c : children[U(j)]) {
        if (len[U(c)] + reach[U(c)] > reach[U(j)]) {
          reach[U(j)] = len[U(c)] + reach[U(c)];
          deepest[U(j)] = deepest[U(c)];
        }
      }
    }
    std::vector<std::pair<double, int>> branches;  // (reach from the spine node, first node)
    for (size_t q = 0; q + 1 < spine.size(); ++q) {
      for (int c : children[U(spine[q])]) {
        if (on_spine[U(c)] || in_leg[U(c)] || sk.joint(c).end_site) continue;
        branches.emplace_back(len[U(c)] + reach[U(c)], c);
      }
    }
    std::sort(branches.begin(), branches.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    if (branches.size() < 2) {
      return Error{"ClassifyBody: expected two arms branching off the trunk, found " + std::to_string(branches.size())};
    }
    std::array<std::vector<int>, 2> arms;
    for (int k = 0; k < 2; ++k) {
      const int first = branches[U(k)].second;
      arms[U(k)] = PathDown(sk, sk.joint(first).parent, deepest[U(first)]);
    }
    // U: the spine node where the higher (later on the path) arm branches.
    u_index = 0;
    for (const auto& arm : arms) {
      u_index = std::max(u_index, U(static_cast<int>(std::find(spine.begin(), spine.end(), arm[0]) - spine.begin())));
    }
    t.upper_trunk = spine[u_index];
    if (lateral(arms[0][1], arms[1][1]) < 0) std::swap(arms[0], arms[1]);
    for (int k = 0; k < 2; ++k) {
      const std::vector<int>& arm = arms[U(k)];
      const Side side = static_cast<Side>(k);
      const int i = LongestBonePair(sk, arm, len, /*need_third_joint=*/false);
      if (i < 0) {
        return Error{"ClassifyBody: the arm starting at '" + sk.joint(arm[1]).name +
                     "' is too short for upper arm and forearm"};
      }
      for (size_t q = 1; q < U(i); ++q) a.Set(arm[q], SegmentClass::kUpperTrunk, side, JointClass::kShoulder);
      a.Set(arm[U(i)], SegmentClass::kUpperArm, side, JointClass::kShoulder);
      a.Set(arm[U(i) + 1], SegmentClass::kForearm, side, JointClass::kElbow);
      // The hand: everything below the forearm (fingers included, via inheritance below).
      if (!sk.joint(arm[U(i) + 2]).end_site) a.Set(arm[U(i) + 2], SegmentClass::kHand, side, JointClass::kWrist);
    }
    return Status::Ok();
  }

  void ClassifySpineAndRest() {
    // The spine path.
    bool below_pelvis = true;  // still on the pelvis' ancestry
    for (size_t q = 0; q < spine.size(); ++q) {
      const int j = spine[q];
      if (sk.joint(j).end_site) break;
      if (q <= u_index && below_pelvis) {
        a.Set(j, SegmentClass::kLowerTrunk, Side::kNone, JointClass::kTrunk);
        if (j == t.pelvis) below_pelvis = false;
        if (q + 1 < spine.size() && PathDown(sk, spine[q + 1], t.pelvis).empty()) below_pelvis = false;
      } else if (q < u_index) {
        a.Set(j, SegmentClass::kMiddleTrunk, Side::kNone, JointClass::kTrunk);
      } else if (q == u_index) {
        a.Set(j, SegmentClass::kUpperTrunk, Side::kNone, JointClass::kTrunk);
      } else {
        a.Set(j, SegmentClass::kHead, Side::kNone, JointClass::kNeck);
      }
    }
    // Joints between the body root and the pelvis off the spine path.
    for (int j : PathDown(sk, t.body_root, t.pelvis)) {
      if (!a.done[U(j)]) a.Set(j, SegmentClass::kLowerTrunk, Side::kNone, JointClass::kTrunk);
    }
    // The rest inherits from its parent (depth-first order: parents first).
    for (int j = 0; j < n; ++j) {
      if (!t.in_body[U(j)] || a.done[U(j)] || j == t.body_root) continue;
      const int p = sk.joint(j).parent;
      const JointClass c = t.joint_class[U(p)] == JointClass::kRoot ? JointClass::kTrunk : t.joint_class[U(p)];
      a.Set(j, t.segment[U(p)], t.side[U(p)], c);
    }
  }

  // Mean over the sampled frames of (p_a - p_b) . left.
  double lateral(int ja, int jb) const {
    double s = 0.0;
    for (const Eigen::Matrix3Xd& p : p_W) s += (p.col(ja) - p.col(jb)).dot(left_W);
    return s;
  }

  const motion::Motion& samples;
  const Skeleton& sk;
  const int n;
  const motion::BodyMeasures& bm;
  BodyTopology& t;
  Assigner a;
  std::vector<Eigen::Matrix3Xd> p_W;     // (used frames) world positions, 3 x n each
  Eigen::Matrix3Xd mean;                 // (3 x n) their mean
  std::vector<double> len;               // (n) length of the bone ending at j
  std::vector<std::vector<int>> children;  // (n)
  std::array<Leg, 2> legs;
  Eigen::Vector3d left_W = Eigen::Vector3d::Zero();
  std::vector<bool> in_leg, on_spine;    // (n)
  std::vector<int> spine;                // body root to the head's leaf
  size_t u_index = 0;                    // spine[u_index]: the upper trunk
};

}  // namespace

Expected<BodyTopology> ClassifyBody(const motion::Motion& samples) {
  const Skeleton& sk = samples.skeleton;
  const int n = sk.num_joints();
  if (samples.clip.num_frames < 1) return Error{"ClassifyBody: the samples have no frames"};
  const motion::BodyMeasures bm = motion::MeasureBody({sk, samples.clip}, samples.X_WS());
  if (bm.pelvis < 0 || bm.feet.size() != 2) {
    return Error{"ClassifyBody: found no two feet (two low leaves meeting well above the floor)"};
  }
  BodyTopology t;
  t.body_root = bm.body_root;
  t.pelvis = bm.pelvis;
  t.floor_height_m = bm.floor_height;
  t.standing_height_m = bm.standing_height;
  t.in_body.assign(U(n), false);
  t.segment.assign(U(n), SegmentClass::kLowerTrunk);
  t.side.assign(U(n), Side::kNone);
  t.joint_class.assign(U(n), JointClass::kTrunk);
  for (int j = 0; j < n; ++j) {
    const int p = sk.joint(j).parent;
    t.in_body[U(j)] = j == t.body_root || (p >= 0 && t.in_body[U(p)]);
  }

  if (Status st = BodyClassifier(samples, bm, &t).Run(); !st) return Error{st.error()};
  t.joint_class[U(t.body_root)] = JointClass::kRoot;
  return t;
}

}  // namespace gaitspace::physics
