#include "gaitspace/gait/posture_space.h"

#include <cmath>

#include <Eigen/SVD>

#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::gait {

namespace {

using motion::Channel;
using motion::Joint;

struct JointChannels {
  motion::EulerOrder order{};
  int rotation_columns[3] = {-1, -1, -1};
  int num_rotations = 0;
  int position_columns[3] = {-1, -1, -1};  // by axis
  int num_positions = 0;
};

JointChannels Classify(const Joint& j) {
  JointChannels c;
  for (size_t k = 0; k < j.channels.size(); ++k) {
    const int col = j.first_channel + static_cast<int>(k);
    const int axis = motion::ChannelAxis(j.channels[k]);
    if (motion::IsRotation(j.channels[k])) {
      if (c.num_rotations < 3) {
        c.order[static_cast<size_t>(c.num_rotations)] = axis;
        c.rotation_columns[c.num_rotations] = col;
      }
      ++c.num_rotations;
    } else {
      c.position_columns[axis] = col;
      ++c.num_positions;
    }
  }
  return c;
}

Eigen::Matrix3d Rz(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

}  // namespace

Eigen::Isometry3d CanonicalFrame::X_CW() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Rz(-yaw);
  X.translation() = -(X.linear() * origin);
  return X;
}

Eigen::Vector3d RotationLog(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d RotationExp(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

Eigen::Matrix3d MeanRotation(const std::vector<Eigen::Matrix3d>& rotations) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const Eigen::Matrix3d& R : rotations) sum += R;
  if (rotations.empty()) return Eigen::Matrix3d::Identity();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

namespace {

// Joints strictly below the body root: their rotations are the posture.
std::vector<bool> BelowBodyRoot(const motion::Skeleton& sk, int body_root) {
  std::vector<bool> below(static_cast<size_t>(sk.num_joints()), false);
  for (int i = body_root + 1; i < sk.num_joints(); ++i) {
    const int p = sk.joint(i).parent;
    below[static_cast<size_t>(i)] = p == body_root || (p >= 0 && below[static_cast<size_t>(p)]);
  }
  return below;
}

}  // namespace

Expected<PostureSpace> PostureSpace::Create(const motion::Motion& motion, int body_root, const CanonicalFrame& frame,
                                            int first_frame, int num_frames) {
  const motion::Skeleton& sk = motion.skeleton;
  if (body_root < 0 || body_root >= sk.num_joints() || sk.joint(body_root).end_site) {
    return Error{"posture space: no body root joint"};
  }
  if (num_frames < 1 || first_frame < 0 || first_frame + num_frames > motion.clip.num_frames) {
    return Error{"posture space: frames " + std::to_string(first_frame) + "+" + std::to_string(num_frames) +
                 " are outside the clip"};
  }
  const int n = sk.num_joints();
  const int nch = sk.num_channels();

  // Static values: channel means over the frames (angles unwrapped first).
  std::vector<double> static_values(static_cast<size_t>(nch), 0.0);
  std::vector<double> v(static_cast<size_t>(num_frames));
  for (int c = 0; c < nch; ++c) {
    for (int f = 0; f < num_frames; ++f) v[static_cast<size_t>(f)] = motion.clip.at(first_frame + f, c);
    motion::UnwrapAngles(v.data(), num_frames, 1);
    double sum = 0.0;
    for (double x : v) sum += x;
    static_values[static_cast<size_t>(c)] = sum / num_frames;
  }

  // Reference rotations: the body root's orientation in the canonical frame and every other
  // three-rotation joint's local rotation, averaged over the frames.
  const std::vector<bool> below = BelowBodyRoot(sk, body_root);
  std::vector<std::vector<Eigen::Matrix3d>> samples(static_cast<size_t>(n));
  std::vector<Eigen::Isometry3d> X_WJ;
  const Eigen::Isometry3d X_CW = frame.X_CW();
  for (int f = first_frame; f < first_frame + num_frames; ++f) {
    motion::ComputeWorldTransforms(sk, motion.clip.frame(f), motion.X_WS(), &X_WJ);
    samples[static_cast<size_t>(body_root)].push_back((X_CW * X_WJ[static_cast<size_t>(body_root)]).linear());
    for (int i = 0; i < n; ++i) {
      if (below[static_cast<size_t>(i)] && !sk.joint(i).end_site && Classify(sk.joint(i)).num_rotations == 3) {
        samples[static_cast<size_t>(i)].push_back(motion::LocalTransform(sk.joint(i), motion.clip.frame(f)).linear());
      }
    }
  }
  std::vector<Eigen::Matrix3d> references(static_cast<size_t>(n), Eigen::Matrix3d::Identity());
  for (int i = 0; i < n; ++i) {
    if (!samples[static_cast<size_t>(i)].empty()) references[static_cast<size_t>(i)] = MeanRotation(samples[static_cast<size_t>(i)]);
  }
  return FromParts(sk, motion.source, body_root, std::move(references), std::move(static_values));
}

Expected<PostureSpace> PostureSpace::FromParts(const motion::Skeleton& sk, const motion::Conventions& source,
                                               int body_root, std::vector<Eigen::Matrix3d> references,
                                               std::vector<double> static_values) {
  const int n = sk.num_joints();
  const int nch = sk.num_channels();
  if (body_root < 0 || body_root >= n || sk.joint(body_root).end_site) return Error{"posture space: no body root joint"};
  if (static_cast<int>(references.size()) != n) return Error{"posture space: references need one rotation per joint"};
  if (static_cast<int>(static_values.size()) != nch) return Error{"posture space: static values need one per channel"};
  for (const Eigen::Matrix3d& R : references) {
    if (!R.allFinite() || !(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0) {
      return Error{"posture space: a reference is not a rotation"};
    }
  }
  const JointChannels root = Classify(sk.joint(body_root));
  if (root.num_rotations != 3 || root.num_positions != 3) {
    return Error{"body root '" + sk.joint(body_root).name + "' needs 3 position and 3 rotation channels"};
  }
  PostureSpace s;
  s.skeleton_ = sk;
  s.source_ = source;
  s.body_root_ = body_root;
  s.reference_ = std::move(references);
  s.static_values_ = std::move(static_values);
  s.in_posture_.assign(static_cast<size_t>(nch), false);

  int column = 0;
  s.blocks_.push_back({PostureBlock::Kind::kRootPosition, body_root, column, -1});
  column += 3;
  s.blocks_.push_back({PostureBlock::Kind::kRootOrientation, body_root, column, -1});
  column += 3;
  for (int c = 0; c < 3; ++c) {
    s.in_posture_[static_cast<size_t>(root.rotation_columns[c])] = true;
    s.in_posture_[static_cast<size_t>(root.position_columns[c])] = true;
  }
  const std::vector<bool> below = BelowBodyRoot(sk, body_root);
  for (int i = 0; i < n; ++i) {
    if (!below[static_cast<size_t>(i)] || sk.joint(i).end_site) continue;
    const JointChannels jc = Classify(sk.joint(i));
    if (jc.num_rotations == 3) {
      s.blocks_.push_back({PostureBlock::Kind::kJointRotation, i, column, -1});
      column += 3;
      for (int c = 0; c < 3; ++c) s.in_posture_[static_cast<size_t>(jc.rotation_columns[c])] = true;
    } else {
      for (size_t k = 0; k < sk.joint(i).channels.size(); ++k) {
        if (!motion::IsRotation(sk.joint(i).channels[k])) continue;
        const int col = sk.joint(i).first_channel + static_cast<int>(k);
        s.blocks_.push_back({PostureBlock::Kind::kChannelAngle, i, column, col});
        s.in_posture_[static_cast<size_t>(col)] = true;
        ++column;
      }
    }
  }
  s.dimension_ = column;

  // The body root's parent chain is static: its pose in the source frame is fixed.
  std::vector<Eigen::Isometry3d> X_SJ;
  motion::ComputeWorldTransforms(sk, s.static_values_, Eigen::Isometry3d::Identity(), &X_SJ);
  const int parent = sk.joint(body_root).parent;
  s.X_SP_ = parent >= 0 ? X_SJ[static_cast<size_t>(parent)] : Eigen::Isometry3d::Identity();
  return s;
}

bool PostureSpace::CompatibleWith(const PostureSpace& other, std::string* why) const {
  if (!skeleton_.SameAs(other.skeleton_, 1e-9, why)) return false;
  if (body_root_ != other.body_root_ || dimension_ != other.dimension_) {
    if (why) *why = "different posture layout";
    return false;
  }
  for (size_t i = 0; i < reference_.size(); ++i) {
    if (!reference_[i].isApprox(other.reference_[i], 1e-9)) {
      if (why) *why = "joint '" + skeleton_.joint(static_cast<int>(i)).name + "' has a different reference rotation";
      return false;
    }
  }
  return true;
}

void PostureSpace::FromFrame(const motion::Motion& motion, int f, const CanonicalFrame& frame, double forward_offset,
                             Eigen::Ref<Eigen::VectorXd> posture) const {
  const std::span<const double> row = motion.clip.frame(f);
  std::vector<Eigen::Isometry3d> X_WJ;
  motion::ComputeWorldTransforms(skeleton_, row, motion.X_WS(), &X_WJ);
  for (const PostureBlock& b : blocks_) {
    switch (b.kind) {
      case PostureBlock::Kind::kRootPosition: {
        const Eigen::Vector3d p = frame.X_CW() * X_WJ[static_cast<size_t>(b.joint)].translation();
        posture.segment<3>(b.column) = Eigen::Vector3d(p.z(), p.x() - forward_offset, p.y());
        break;
      }
      case PostureBlock::Kind::kRootOrientation: {
        const Eigen::Matrix3d R_CB = frame.X_CW().linear() * X_WJ[static_cast<size_t>(b.joint)].linear();
        posture.segment<3>(b.column) = RotationLog(reference(b.joint).transpose() * R_CB);
        break;
      }
      case PostureBlock::Kind::kJointRotation: {
        const Eigen::Matrix3d R = motion::LocalTransform(skeleton_.joint(b.joint), row).linear();
        posture.segment<3>(b.column) = RotationLog(reference(b.joint).transpose() * R);
        break;
      }
      case PostureBlock::Kind::kChannelAngle:
        posture[b.column] = row[static_cast<size_t>(b.channel)];
        break;
    }
  }
}

Eigen::MatrixXd PostureSpace::FromFrames(const motion::Motion& motion, int first, int count,
                                         const CanonicalFrame& frame, double speed) const {
  Eigen::MatrixXd P(count, dimension_);
  Eigen::VectorXd row(dimension_);
  for (int i = 0; i < count; ++i) {
    FromFrame(motion, first + i, frame, speed * i * motion.clip.frame_time, row);
    P.row(i) = row.transpose();
  }
  for (const PostureBlock& b : blocks_) {
    if (b.kind == PostureBlock::Kind::kChannelAngle) motion::UnwrapAngles(&P(0, b.column), count, 1);
  }
  return P;
}

void PostureSpace::ToChannels(const Eigen::Ref<const Eigen::VectorXd>& posture, double forward_offset,
                              std::span<const double> previous, std::span<double> channels) const {
  for (size_t c = 0; c < channels.size(); ++c) {
    if (!in_posture_[c]) channels[c] = static_values_[c];
  }
  auto write_euler = [&](const JointChannels& jc, const Eigen::Matrix3d& R) {
    const Eigen::Vector3d angles = motion::MatrixToEuler(R, jc.order);
    for (int k = 0; k < 3; ++k) {
      const size_t col = static_cast<size_t>(jc.rotation_columns[k]);
      channels[col] = previous.empty() ? angles[k] : motion::WrapNear(angles[k], previous[col]);
    }
  };
  const Eigen::Isometry3d X_SW = WorldFromSource(source_.up).inverse();
  for (const PostureBlock& b : blocks_) {
    const Joint& j = skeleton_.joint(b.joint);
    switch (b.kind) {
      case PostureBlock::Kind::kRootPosition:
        break;  // written with the orientation below
      case PostureBlock::Kind::kRootOrientation: {
        Eigen::Isometry3d X_CB = Eigen::Isometry3d::Identity();
        X_CB.linear() = reference(b.joint) * RotationExp(posture.segment<3>(b.column));
        X_CB.translation() = Eigen::Vector3d(posture[1] + forward_offset, posture[2], posture[0]);
        // The canonical frame is the output's world; express the root in its parent's frame.
        const Eigen::Isometry3d X_PB = X_SP_.inverse() * X_SW * X_CB;
        const JointChannels jc = Classify(j);
        for (int a = 0; a < 3; ++a) channels[static_cast<size_t>(jc.position_columns[a])] = X_PB.translation()[a];
        write_euler(jc, X_PB.linear());
        break;
      }
      case PostureBlock::Kind::kJointRotation:
        write_euler(Classify(j), reference(b.joint) * RotationExp(posture.segment<3>(b.column)));
        break;
      case PostureBlock::Kind::kChannelAngle:
        channels[static_cast<size_t>(b.channel)] = posture[b.column];
        break;
    }
  }
}

}  // namespace gaitspace::gait
