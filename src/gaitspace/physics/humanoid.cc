#include "gaitspace/physics/humanoid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <sstream>

#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/base/xml_escape.h"
#include "gaitspace/physics/foot_fit.h"
#include "gaitspace/physics/humanoid_mjcf.h"

namespace gaitspace::physics {

namespace {

using motion::Channel;
using motion::Joint;
using motion::Skeleton;

size_t U(int i) { return static_cast<size_t>(i); }

constexpr double kBoneWeightPad = 0.02;   // m added to each body's bone length for mass sharing

bool InRange(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

Eigen::Quaterniond Quat(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}


std::vector<int> RotationColumns(const Joint& j) {
  std::vector<int> cols;
  for (size_t k = 0; k < j.channels.size(); ++k) {
    if (motion::IsRotation(j.channels[k])) cols.push_back(j.first_channel + static_cast<int>(k));
  }
  return cols;
}

motion::EulerOrder RotationOrder(const Joint& j) {
  motion::EulerOrder order{};
  int r = 0;
  for (Channel c : j.channels) {
    if (motion::IsRotation(c) && r < 3) order[U(r++)] = motion::ChannelAxis(c);
  }
  return order;
}

}  // namespace

bool HumanoidOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* field, double v, const char* range) {
    if (error != nullptr) {
      std::ostringstream s;
      s << "HumanoidOptions." << field << " = " << v << " is outside " << range;
      *error = s.str();
    }
    return false;
  };
  if (!InRange(total_mass_kg, 1e-9, 1000) || total_mass_kg <= 0) return fail("total_mass_kg", total_mass_kg, "(0, 1000] kg");
  if (!InRange(timestep_s, 1e-12, 0.01) || timestep_s <= 0) return fail("timestep_s", timestep_s, "(0, 0.01] s");
  if (!InRange(friction, 1e-12, 10) || friction <= 0) return fail("friction", friction, "(0, 10]");
  if (!InRange(armature, 0, 10)) return fail("armature", armature, "[0, 10] kg m^2");
  if (!InRange(damping, 0, 1000)) return fail("damping", damping, "[0, 1000] N m s/rad");
  if (!InRange(gravity, 0, 100)) return fail("gravity", gravity, "[0, 100] m/s^2");
  if (!std::isnan(floor_height_m) && !InRange(floor_height_m, -1000, 1000)) {
    return fail("floor_height_m", floor_height_m, "[-1000, 1000] m");
  }
  return true;
}

namespace {

// Segment masses (segment_table.h fractions of the total) split over each segment's bodies by
// bone length (a sole's body by its boxes' length); a segment the rig lacks (hands, head, a
// middle trunk) gives its mass to its neighbour. Sets h->bodies[b].mass_kg.
void DistributeSegmentMasses(const HumanoidOptions& options, const std::vector<std::vector<int>>& children,
                             const std::map<int, std::vector<SoleBox>>& boxes, Humanoid* h_out) {
  Humanoid& h = *h_out;
  auto key = [](SegmentClass c, Side s) { return static_cast<int>(c) * 3 + static_cast<int>(s) + 1; };
  std::map<int, double> segment_mass;
  std::map<int, std::vector<int>> segment_bodies;
  for (int c = 0; c < kNumSegmentClasses; ++c) {
    const SegmentClass sc = static_cast<SegmentClass>(c);
    const double m = SegmentMassFraction(sc) * options.total_mass_kg;
    if (SegmentCount(sc) == 1) {
      segment_mass[key(sc, Side::kNone)] = m;
    } else {
      segment_mass[key(sc, Side::kLeft)] = m;
      segment_mass[key(sc, Side::kRight)] = m;
    }
  }
  for (int b = 1; b < h.nbody; ++b) {
    const HumanoidBody& body = h.bodies[U(b)];
    const Side s = SegmentCount(body.segment) == 1 ? Side::kNone : body.side;
    segment_bodies[key(body.segment, s)].push_back(b);
  }
  auto empty = [&](SegmentClass c, Side s) { return segment_bodies[key(c, s)].empty(); };
  auto move_mass = [&](SegmentClass from, Side sf, SegmentClass to, Side st, double share) {
    const double m = segment_mass[key(from, sf)] * share;
    segment_mass[key(to, st)] += m;
    segment_mass[key(from, sf)] -= m;
  };
  for (Side s : {Side::kLeft, Side::kRight}) {
    if (empty(SegmentClass::kHand, s)) move_mass(SegmentClass::kHand, s, SegmentClass::kForearm, s, 1.0);
  }
  if (empty(SegmentClass::kHead, Side::kNone)) {
    move_mass(SegmentClass::kHead, Side::kNone, SegmentClass::kUpperTrunk, Side::kNone, 1.0);
  }
  if (empty(SegmentClass::kMiddleTrunk, Side::kNone)) {
    const bool upper = !empty(SegmentClass::kUpperTrunk, Side::kNone);
    if (upper) move_mass(SegmentClass::kMiddleTrunk, Side::kNone, SegmentClass::kUpperTrunk, Side::kNone, 0.5);
    move_mass(SegmentClass::kMiddleTrunk, Side::kNone, SegmentClass::kLowerTrunk, Side::kNone, 1.0);
  }
  if (empty(SegmentClass::kUpperTrunk, Side::kNone)) {
    move_mass(SegmentClass::kUpperTrunk, Side::kNone, SegmentClass::kLowerTrunk, Side::kNone, 1.0);
  }
  auto weight = [&](int b) {
    const int j = h.bodies[U(b)].joint;
    double w = 0.0;
    if (boxes.count(j) != 0) {
      for (const SoleBox& box : boxes.at(j)) w += 2.0 * box.half_size.x();
      return w;
    }
    for (int c : children[U(j)]) w += h.joints[U(c)].translation.norm();
    return w + kBoneWeightPad;
  };
  for (auto& [k, bodies] : segment_bodies) {
    if (bodies.empty()) continue;
    double total = 0.0;
    for (int b : bodies) total += weight(b);
    for (int b : bodies) h.bodies[U(b)].mass_kg = segment_mass[k] * weight(b) / total;
  }

}

}  // namespace

Expected<Humanoid> BuildHumanoid(const motion::Motion& samples, const std::vector<Eigen::Matrix3d>& references,
                                 const HumanoidOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{"BuildHumanoid: " + why};
  const Skeleton& sk = samples.skeleton;
  const int n = sk.num_joints();
  const motion::Clip& clip = samples.clip;
  if (references.size() != U(n)) {
    return Error{"BuildHumanoid: got " + std::to_string(references.size()) + " reference rotations for a skeleton of " +
                 std::to_string(n) + " joints (need one per joint, end sites included)"};
  }
  for (int j = 0; j < n; ++j) {
    const Eigen::Matrix3d& R = references[U(j)];
    if (!R.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0) {
      return Error{"BuildHumanoid: reference rotation of joint '" + sk.joint(j).name + "' is not a rotation"};
    }
  }
  if (clip.num_frames < 1) return Error{"BuildHumanoid: the samples have no frames"};
  if (clip.num_channels != sk.num_channels() ||
      clip.values.size() != U(clip.num_frames) * U(clip.num_channels)) {
    return Error{"BuildHumanoid: the samples' frames do not match the skeleton's channels"};
  }
  for (double v : clip.values) {
    if (!std::isfinite(v)) return Error{"BuildHumanoid: the samples hold a non-finite value"};
  }

  Expected<BodyTopology> topo = ClassifyBody(samples);
  if (!topo) return Error{"BuildHumanoid: " + topo.error()};
  Humanoid h;
  h.skeleton = sk;
  h.topology = std::move(topo).value();
  const BodyTopology& t = h.topology;
  h.total_mass_kg = options.total_mass_kg;
  h.num_channels = sk.num_channels();
  if (!std::isnan(options.floor_height_m)) {
    h.floor_height_m = options.floor_height_m;
  } else {
    h.floor_height_m = std::abs(t.floor_height_m) <= 0.25 * t.standing_height_m ? 0.0 : t.floor_height_m;
  }

  // Mean of every channel, and circular mean of rotation channels.
  std::vector<double> mean(U(clip.num_channels), 0.0), sin_sum(U(clip.num_channels), 0.0),
      cos_sum(U(clip.num_channels), 0.0);
  for (int f = 0; f < clip.num_frames; ++f) {
    for (int c = 0; c < clip.num_channels; ++c) {
      const double v = clip.at(f, c);
      mean[U(c)] += v / clip.num_frames;
      sin_sum[U(c)] += std::sin(v);
      cos_sum[U(c)] += std::cos(v);
    }
  }

  // Joints: kinds and translations.
  h.joints.resize(U(n));
  for (int j = 0; j < n; ++j) {
    const Joint& joint = sk.joint(j);
    HumanoidJoint& hj = h.joints[U(j)];
    hj.reference = references[U(j)];
    hj.translation = joint.offset;
    for (size_t k = 0; k < joint.channels.size(); ++k) {
      if (!motion::IsRotation(joint.channels[k])) {
        hj.translation[motion::ChannelAxis(joint.channels[k])] = mean[U(joint.first_channel) + k];
      }
    }
    if (!t.in_body[U(j)]) continue;
    hj.body_name = joint.name;
    const std::vector<int> rot = RotationColumns(joint);
    if (j == t.body_root) {
      hj.kind = JointKind::kFree;
    } else if (joint.end_site) {
      hj.kind = JointKind::kEndSite;
    } else if (rot.size() == 3) {
      hj.kind = JointKind::kBall;
    } else if (!rot.empty()) {
      hj.kind = JointKind::kHinge;
      hj.hinge_columns = rot;
      for (int c : rot) hj.hinge_reference.push_back(std::atan2(sin_sum[U(c)], cos_sum[U(c)]));
    } else {
      hj.kind = JointKind::kFixed;
    }
    if (hj.kind != JointKind::kBall) hj.reference = Eigen::Matrix3d::Identity();
  }

  // Sole boxes.
  std::map<int, std::vector<SoleBox>> boxes;  // joint -> its sole boxes
  const std::array<FootFit, 2> fits = FitFeet(samples, t.feet, t.forward_W, h.floor_height_m, t.standing_height_m);
  for (int k = 0; k < 2; ++k) {
    h.stance_frames[U(k)] = fits[U(k)].stance_frame;
    h.feet[U(k)] = fits[U(k)];
    for (const SoleBox& b : fits[U(k)].boxes) boxes[b.joint].push_back(b);
  }

  // MuJoCo bodies in skeleton (depth-first) order, which is MuJoCo's body order.
  std::vector<std::vector<int>> children(U(n));
  for (int j = 0; j < n; ++j) {
    if (sk.joint(j).parent >= 0 && t.in_body[U(j)]) children[U(sk.joint(j).parent)].push_back(j);
  }
  h.bodies.push_back({"world", -1, SegmentClass::kLowerTrunk, Side::kNone, 0.0});
  std::vector<int> body_of(U(n), -1);
  for (int j = 0; j < n; ++j) {
    HumanoidJoint& hj = h.joints[U(j)];
    if (hj.kind == JointKind::kNone || hj.kind == JointKind::kEndSite) continue;
    body_of[U(j)] = static_cast<int>(h.bodies.size());
    hj.body_id = body_of[U(j)];
    h.bodies.push_back({sk.joint(j).name, j, t.segment[U(j)], t.side[U(j)], 0.0});
  }
  h.nbody = static_cast<int>(h.bodies.size());

  DistributeSegmentMasses(options, children, boxes, &h);

  // Dofs, addresses.
  int qadr = 0, dadr = 0;
  for (int j = 0; j < n; ++j) {
    HumanoidJoint& hj = h.joints[U(j)];
    int nq = 0;
    switch (hj.kind) {
      case JointKind::kFree: nq = 7, hj.num_dofs = 6; break;
      case JointKind::kBall: nq = 4, hj.num_dofs = 3; break;
      case JointKind::kHinge: nq = static_cast<int>(hj.hinge_columns.size()), hj.num_dofs = nq; break;
      default: break;
    }
    if (hj.num_dofs == 0) continue;
    hj.qpos_address = qadr;
    hj.dof_address = dadr;
    qadr += nq;
    dadr += hj.num_dofs;
    const JointClass jc = t.joint_class[U(j)];
    for (int d = 0; d < hj.num_dofs; ++d) {
      h.dofs.push_back({j, jc, TorqueLimitPerKg(jc) * options.total_mass_kg});
    }
  }
  h.nq = qadr;
  h.nv = dadr;

  // Sole points.
  for (int k = 0; k < 2; ++k) {
    for (const SoleBox& box : fits[U(k)].boxes) {
      const Eigen::Matrix<double, 3, 4> c = box.BottomCorners();
      for (int i = 0; i < 4; ++i) h.soles[U(k)].push_back({body_of[U(box.joint)], c.col(i)});
    }
  }

  // The MJCF document (humanoid_mjcf.h), end sites numbered in its order first.
  MjcfLayout layout;
  motion::ComputeWorldTransforms(sk, clip.frame(0), samples.X_WS(), &layout.X_WJ0);
  layout.children = std::move(children);
  layout.body_of = std::move(body_of);
  layout.boxes = std::move(boxes);
  layout.body_root = t.body_root;
  AssignSites(layout, &h);
  h.mjcf = HumanoidMjcf(h, options, layout);
  return h;
}

Expected<MjModelPtr> LoadModel(const Humanoid& h) {
  constexpr const char* kFile = "gaitspace_humanoid.xml";
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kFile, static_cast<int>(h.mjcf.size())) != 0) {
    return Error{"LoadModel: cannot allocate the MuJoCo virtual file"};
  }
  const int index = mj_findFileVFS(vfs.get(), kFile);
  std::memcpy(vfs->filedata[index], h.mjcf.data(), h.mjcf.size());
  char error[1000] = "";
  MjModelPtr m(mj_loadXML(kFile, vfs.get(), error, sizeof error));
  mj_deleteVFS(vfs.get());
  if (!m) return Error{std::string("LoadModel: MuJoCo rejected the humanoid: ") + error};
  auto mismatch = [&](const std::string& what) { return Error{"LoadModel: the compiled model's " + what + " differs from the humanoid's"}; };
  if (m->nq != h.nq) return mismatch("nq");
  if (m->nv != h.nv) return mismatch("nv");
  if (m->nbody != h.nbody) return mismatch("nbody");
  for (const HumanoidJoint& hj : h.joints) {
    if (hj.kind == JointKind::kNone) continue;
    if (hj.kind == JointKind::kEndSite) {
      if (hj.site_id < 0 || hj.site_id >= m->nsite || m->site_bodyid[hj.site_id] != hj.body_id) return mismatch("site of " + hj.body_name);
      continue;
    }
    if (hj.body_id < 0 || hj.body_id >= m->nbody) return mismatch("body of " + hj.body_name);
    if (m->body_jntnum[hj.body_id] != (hj.num_dofs == 0 ? 0 : hj.kind == JointKind::kHinge ? hj.num_dofs : 1)) {
      return mismatch("joint count of " + hj.body_name);
    }
    if (hj.num_dofs > 0) {
      const int jnt = m->body_jntadr[hj.body_id];
      if (m->jnt_qposadr[jnt] != hj.qpos_address || m->jnt_dofadr[jnt] != hj.dof_address) {
        return mismatch("qpos/dof address of " + hj.body_name);
      }
    }
  }
  return m;
}

void PoseToQpos(const Humanoid& h, const mjModel* m, std::span<const double> channels, const Eigen::Isometry3d& X_WS,
                double* qpos) {
  assert(m->nq == h.nq && static_cast<int>(channels.size()) == h.num_channels);
  (void)m;
  const Skeleton& sk = h.skeleton;
  for (int j = 0; j < sk.num_joints(); ++j) {
    const HumanoidJoint& hj = h.joints[U(j)];
    double* q = qpos + hj.qpos_address;
    switch (hj.kind) {
      case JointKind::kFree: {
        // World pose of the body root: the chain above it only.
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        for (int a = j; a >= 0; a = sk.joint(a).parent) X = motion::LocalTransform(sk.joint(a), channels) * X;
        X = X_WS * X;
        const Eigen::Quaterniond r = Quat(X.linear());
        q[0] = X.translation().x(), q[1] = X.translation().y(), q[2] = X.translation().z();
        q[3] = r.w(), q[4] = r.x(), q[5] = r.y(), q[6] = r.z();
        break;
      }
      case JointKind::kBall: {
        const Eigen::Matrix3d R = motion::LocalTransform(sk.joint(j), channels).linear();
        const Eigen::Quaterniond r = Quat(hj.reference.transpose() * R);
        q[0] = r.w(), q[1] = r.x(), q[2] = r.y(), q[3] = r.z();
        break;
      }
      case JointKind::kHinge:
        for (size_t k = 0; k < hj.hinge_columns.size(); ++k) {
          q[k] = motion::WrapNear(channels[U(hj.hinge_columns[k])], hj.hinge_reference[k]);
        }
        break;
      default: break;
    }
  }
}

bool QposToPose(const Humanoid& h, const mjModel* m, const double* qpos, const Eigen::Isometry3d& X_WS,
                std::span<double> channels) {
  assert(m->nq == h.nq && static_cast<int>(channels.size()) == h.num_channels);
  (void)m;
  const Skeleton& sk = h.skeleton;
  // Sets a joint's rotation channels to R, nearest to their current values.
  auto set_rotation = [&](const Joint& joint, const Eigen::Matrix3d& R) {
    const std::vector<int> cols = RotationColumns(joint);
    const motion::EulerOrder order = RotationOrder(joint);
    const Eigen::Vector3d a = motion::MatrixToEuler(R, order);
    const Eigen::Vector3d b(a[0] + std::numbers::pi, std::numbers::pi - a[1], a[2] + std::numbers::pi);
    auto near = [&](const Eigen::Vector3d& e, Eigen::Vector3d* out) {
      double cost = 0.0;
      for (int k = 0; k < 3; ++k) {
        (*out)[k] = motion::WrapNear(e[k], channels[U(cols[U(k)])]);
        cost += std::abs((*out)[k] - channels[U(cols[U(k)])]);
      }
      return cost;
    };
    Eigen::Vector3d ea, eb;
    const Eigen::Vector3d& e = near(a, &ea) <= near(b, &eb) ? ea : eb;
    for (int k = 0; k < 3; ++k) channels[U(cols[U(k)])] = e[k];
  };
  for (int j = 0; j < sk.num_joints(); ++j) {
    const HumanoidJoint& hj = h.joints[U(j)];
    const Joint& joint = sk.joint(j);
    const double* q = qpos + hj.qpos_address;
    switch (hj.kind) {
      case JointKind::kFree: {
        Eigen::Isometry3d X_WP = X_WS;
        std::vector<int> chain;
        for (int a = joint.parent; a >= 0; a = sk.joint(a).parent) chain.push_back(a);
        for (auto it = chain.rbegin(); it != chain.rend(); ++it) X_WP = X_WP * motion::LocalTransform(sk.joint(*it), channels);
        Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
        X_WR.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
        X_WR.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
        const Eigen::Isometry3d X_PR = X_WP.inverse() * X_WR;
        const std::vector<int> rot = RotationColumns(joint);
        const int num_pos = static_cast<int>(joint.channels.size() - rot.size());
        if ((rot.size() != 0 && rot.size() != 3) || (num_pos != 0 && num_pos != 3)) return false;
        if (num_pos == 0 && (X_PR.translation() - joint.offset).norm() > 1e-6) return false;
        if (rot.empty() && (X_PR.linear() - Eigen::Matrix3d::Identity()).norm() > 1e-6) return false;
        for (size_t k = 0; k < joint.channels.size(); ++k) {
          if (!motion::IsRotation(joint.channels[k])) {
            channels[U(joint.first_channel) + k] = X_PR.translation()[motion::ChannelAxis(joint.channels[k])];
          }
        }
        if (!rot.empty()) set_rotation(joint, X_PR.linear());
        break;
      }
      case JointKind::kBall:
        set_rotation(joint, hj.reference * Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix());
        break;
      case JointKind::kHinge:
        for (size_t k = 0; k < hj.hinge_columns.size(); ++k) channels[U(hj.hinge_columns[k])] = q[k];
        break;
      default: break;
    }
  }
  return true;
}

}  // namespace gaitspace::physics
