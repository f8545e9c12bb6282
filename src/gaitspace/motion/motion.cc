#include "gaitspace/motion/motion.h"

#include <numbers>

#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/bvh_writer.h"
#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::motion {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Multiplies every rotation channel by `angle_factor` and every position channel and offset by
// `length_factor`.
void ScaleChannels(Skeleton* skeleton, Clip* clip, double length_factor, double angle_factor) {
  skeleton->ScaleLengths(length_factor);
  std::vector<double> factor(static_cast<size_t>(skeleton->num_channels()));
  for (const Joint& j : skeleton->joints()) {
    for (size_t k = 0; k < j.channels.size(); ++k) {
      factor[static_cast<size_t>(j.first_channel) + k] = IsRotation(j.channels[k]) ? angle_factor : length_factor;
    }
  }
  for (int f = 0; f < clip->num_frames; ++f) {
    std::span<double> row = clip->frame(f);
    for (size_t c = 0; c < row.size(); ++c) row[c] *= factor[c];
  }
}

}  // namespace

Motion Normalize(BvhDocument doc, const ConventionOptions& options) {
  ScaleChannels(&doc.skeleton, &doc.clip, 1.0, kDegToRad);
  Motion m;
  m.source = DetectConventions(doc, options);
  ScaleChannels(&doc.skeleton, &doc.clip, MetresPerUnit(m.source.unit), 1.0);
  m.skeleton = std::move(doc.skeleton);
  m.clip = std::move(doc.clip);
  return m;
}

BvhDocument Denormalize(const Motion& motion) {
  BvhDocument doc{motion.skeleton, motion.clip};
  ScaleChannels(&doc.skeleton, &doc.clip, 1.0 / MetresPerUnit(motion.source.unit), 1.0 / kDegToRad);
  return doc;
}

Expected<Motion> ConvertConventions(const Motion& motion, const Conventions& target) {
  Motion out = motion;
  out.source = target;
  out.source.unit_detected = out.source.up_detected = false;
  if (target.up == motion.source.up) return out;
  // C maps the old source frame to the new one; only the roots change.
  const Eigen::Matrix3d C = (WorldFromSource(target.up).inverse() * motion.X_WS()).linear();
  for (int i = 0; i < out.skeleton.num_joints(); ++i) {
    const Joint& j = out.skeleton.joint(i);
    if (j.parent >= 0) continue;
    int rot_col[3] = {-1, -1, -1}, pos_col[3] = {-1, -1, -1};
    EulerOrder order{};
    int nrot = 0, npos = 0;
    for (size_t k = 0; k < j.channels.size(); ++k) {
      const int col = j.first_channel + static_cast<int>(k);
      if (IsRotation(j.channels[k])) {
        order[static_cast<size_t>(nrot)] = ChannelAxis(j.channels[k]);
        rot_col[nrot++] = col;
      } else {
        pos_col[ChannelAxis(j.channels[k])] = col;
        ++npos;
      }
    }
    if (nrot != 3 || (npos != 0 && npos != 3)) {
      return Error{"root '" + j.name + "': changing the up axis needs 3 rotation channels and 3 or 0 position channels"};
    }
    for (int f = 0; f < out.clip.num_frames; ++f) {
      const Eigen::Isometry3d X = LocalTransform(j, motion.clip.frame(f));
      const Eigen::Vector3d angles = MatrixToEuler(C * X.linear(), order);
      for (int k = 0; k < 3; ++k) {
        // Keep the angle on the same turn as the previous frame so channels stay continuous.
        double a = angles[k];
        if (f > 0) a = WrapNear(a, out.clip.at(f - 1, rot_col[k]));
        out.clip.at(f, rot_col[k]) = a;
      }
      if (npos == 3) {
        const Eigen::Vector3d t = C * X.translation();
        for (int k = 0; k < 3; ++k) out.clip.at(f, pos_col[k]) = t[k];
      }
    }
  }
  // Offsets of roots are rotated too (they are the translation where no channel overrides).
  std::vector<Joint> joints = out.skeleton.joints();
  for (Joint& j : joints) {
    if (j.parent < 0) j.offset = C * j.offset;
  }
  Expected<Skeleton> sk = Skeleton::Create(std::move(joints));
  if (!sk) return std::move(sk).take_error();
  out.skeleton = std::move(sk).value();
  return out;
}

Expected<Motion> ReadMotion(const std::string& path, const ConventionOptions& options) {
  Expected<BvhDocument> doc = ReadBvhFile(path);
  if (!doc) return std::move(doc).take_error();
  return Normalize(std::move(doc).value(), options);
}

Status WriteMotion(const std::string& path, const Motion& motion) {
  return WriteBvhFile(path, Denormalize(motion));
}

}  // namespace gaitspace::motion
