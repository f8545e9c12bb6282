// PostureSpace (posture_space.h): invalid input first, then the layout, the exact round trip
// frames -> postures -> channels -> forward kinematics, and the rotation helpers.
#include "gaitspace/gait/posture_space.h"

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walks.h"

#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/procedural_walker.h"
#include "test_paths.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;
using motion::Channel;

motion::Motion Walk(double stature_m = 1.75, int cycles = 2, double fps = 30) {
  return testing::Walk(motion::WalkStyle(), cycles, fps, stature_m);
}

int BodyRoot(const motion::Motion& m) { return motion::MeasureBody({m.skeleton, m.clip}, m.X_WS()).body_root; }

// Whether joint i is in the subtree of `root` (root included).
std::vector<bool> Subtree(const motion::Skeleton& sk, int root) {
  std::vector<bool> in(static_cast<size_t>(sk.num_joints()), false);
  for (int i = 0; i < sk.num_joints(); ++i) {
    const int p = sk.joint(i).parent;
    in[static_cast<size_t>(i)] = i == root || (p >= 0 && in[static_cast<size_t>(p)]);
  }
  return in;
}

// The walker below a static parent joint "Stage" with a non-trivial pose (rotated, shifted), so
// the body root's parent chain is not the identity.
motion::Motion WithStaticParent(const motion::Motion& walk) {
  std::vector<motion::Joint> joints;
  joints.push_back({"Stage",
                    -1,
                    {0.1, 0.2, -0.3},
                    {Channel::kXposition, Channel::kYposition, Channel::kZposition, Channel::kZrotation,
                     Channel::kXrotation, Channel::kYrotation}});
  for (motion::Joint j : walk.skeleton.joints()) {
    j.parent += 1;  // -1 (the walker's root) becomes Stage
    joints.push_back(j);
  }
  motion::Motion m;
  m.skeleton = *motion::Skeleton::Create(std::move(joints));
  m.source = walk.source;
  m.clip.frame_time = walk.clip.frame_time;
  m.clip.num_frames = walk.clip.num_frames;
  m.clip.num_channels = m.skeleton.num_channels();
  const double stage[6] = {0.5, -0.02, 1.5, 0.3, -0.2, 1.1};
  for (int f = 0; f < walk.clip.num_frames; ++f) {
    m.clip.values.insert(m.clip.values.end(), stage, stage + 6);
    const std::span<const double> row = walk.clip.frame(f);
    m.clip.values.insert(m.clip.values.end(), row.begin(), row.end());
  }
  return m;
}

// A root with one single-axis hinge whose angle turns past +-pi (so the clip's values wrap).
motion::Motion HingeMotion() {
  std::vector<motion::Joint> joints;
  joints.push_back({"root",
                    -1,
                    {0, 0, 1},
                    {Channel::kXposition, Channel::kYposition, Channel::kZposition, Channel::kZrotation,
                     Channel::kXrotation, Channel::kYrotation}});
  joints.push_back({"hinge", 0, {0, 0.2, -0.5}, {Channel::kXrotation}});
  joints.push_back({"hinge_End", 1, {0, 0, -0.4}, {}, 0, true});
  joints.push_back({"leg", 0, {0, -0.2, -0.5}, {Channel::kYrotation, Channel::kZrotation}});
  joints.push_back({"leg_End", 3, {0, 0, -0.4}, {}, 0, true});
  motion::Motion m;
  m.skeleton = *motion::Skeleton::Create(std::move(joints));
  m.source.up = motion::UpAxis::kZ;
  m.clip.frame_time = 0.05;
  m.clip.num_frames = 60;
  m.clip.num_channels = m.skeleton.num_channels();
  for (int f = 0; f < m.clip.num_frames; ++f) {
    const double t = f * m.clip.frame_time;
    const double row[9] = {0.8 * t,
                           0.02 * std::sin(3 * t),
                           1.0 + 0.01 * std::cos(6 * t),
                           0.1 * std::sin(2 * t),
                           0.05,
                           -0.1,
                           std::remainder(2.5 * t, 2 * kPi),
                           0.3 * std::sin(4 * t),
                           -0.2};
    m.clip.values.insert(m.clip.values.end(), row, row + 9);
  }
  return m;
}

// frames -> FromFrames -> ToChannels -> FK reproduces every body joint's position in the
// canonical frame; and the output frames give back the same postures.
void ExpectExactRoundTrip(const motion::Motion& m, const CanonicalFrame& frame, double speed, double tolerance_m) {
  const int body_root = BodyRoot(m);
  ASSERT_GE(body_root, 0);
  const int n = m.clip.num_frames;
  Expected<PostureSpace> space = PostureSpace::Create(m, body_root, frame, 0, n);
  ASSERT_TRUE(space.ok()) << space.error();
  const Eigen::MatrixXd postures = space->FromFrames(m, 0, n, frame, speed);
  ASSERT_EQ(postures.rows(), n);
  ASSERT_EQ(postures.cols(), space->dimension());
  ASSERT_TRUE(postures.allFinite());

  const std::vector<bool> body = Subtree(m.skeleton, body_root);
  motion::Motion out;
  out.skeleton = m.skeleton;
  out.source = m.source;
  out.clip.frame_time = m.clip.frame_time;
  out.clip.num_frames = n;
  out.clip.num_channels = m.skeleton.num_channels();
  out.clip.values.resize(m.clip.values.size());
  Eigen::Matrix3Xd p_data, p_back;
  double worst = 0;
  for (int f = 0; f < n; ++f) {
    const double offset = speed * f * m.clip.frame_time;
    const std::span<const double> previous =
        f > 0 ? std::span<const double>(out.clip.frame(f - 1)) : std::span<const double>();
    space->ToChannels(postures.row(f).transpose(), offset, previous, out.clip.frame(f));
    motion::ComputeWorldPositions(m.skeleton, m.clip.frame(f), frame.X_CW() * m.X_WS(), &p_data);
    motion::ComputeWorldPositions(out.skeleton, out.clip.frame(f), out.X_WS(), &p_back);
    for (int j = 0; j < m.skeleton.num_joints(); ++j) {
      if (body[static_cast<size_t>(j)]) worst = std::max(worst, (p_data.col(j) - p_back.col(j)).norm());
    }
  }
  EXPECT_LT(worst, tolerance_m);

  // The output, read in its own world (= the canonical frame), gives the same postures.
  const Eigen::MatrixXd again = space->FromFrames(out, 0, n, CanonicalFrame{}, speed);
  EXPECT_LT((again - postures).cwiseAbs().maxCoeff(), 1e-9);
  // Continuity: the output's channels never jump by pi or more between frames.
  for (int f = 1; f < n; ++f) {
    for (int c = 0; c < out.clip.num_channels; ++c) {
      ASSERT_LT(std::abs(out.clip.at(f, c) - out.clip.at(f - 1, c)), kPi) << "frame " << f << " channel " << c;
    }
  }
}

TEST(PostureSpaceTest, CreateRejectsABadBodyRoot) {
  const motion::Motion m = Walk();
  const CanonicalFrame frame;
  for (int root : {-1, m.skeleton.num_joints(), m.skeleton.num_joints() + 5}) {
    Expected<PostureSpace> s = PostureSpace::Create(m, root, frame, 0, 10);
    ASSERT_FALSE(s.ok()) << root;
    EXPECT_THAT(s.error(), HasSubstr("body root")) << s.error();
  }
  int end_site = -1;
  for (int i = 0; i < m.skeleton.num_joints(); ++i) {
    if (m.skeleton.joint(i).end_site) end_site = i;
  }
  ASSERT_GE(end_site, 0);
  Expected<PostureSpace> s = PostureSpace::Create(m, end_site, frame, 0, 10);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error(), HasSubstr("body root")) << s.error();
}

TEST(PostureSpaceTest, CreateRejectsFramesOutsideTheClip) {
  const motion::Motion m = Walk();
  const int n = m.clip.num_frames;
  const int root = BodyRoot(m);
  for (auto [first, count] : {std::pair{0, 0}, std::pair{-1, 5}, std::pair{0, n + 1}, std::pair{n - 3, 4},
                              std::pair{n, 1}, std::pair{3, -2}}) {
    Expected<PostureSpace> s = PostureSpace::Create(m, root, CanonicalFrame{}, first, count);
    ASSERT_FALSE(s.ok()) << first << "+" << count;
    EXPECT_THAT(s.error(), HasSubstr("outside the clip")) << s.error();
    EXPECT_THAT(s.error(), HasSubstr(std::to_string(first) + "+" + std::to_string(count))) << s.error();
  }
  EXPECT_TRUE(PostureSpace::Create(m, root, CanonicalFrame{}, n - 1, 1).ok());
}

TEST(PostureSpaceTest, CreateRejectsABodyRootWithoutThreePositionAndThreeRotationChannels) {
  const motion::Motion m = Walk();
  const int spine = m.skeleton.FindJoint("Spine");  // 3 rotation channels, no position
  ASSERT_GE(spine, 0);
  Expected<PostureSpace> s = PostureSpace::Create(m, spine, CanonicalFrame{}, 0, 10);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error(), HasSubstr("'Spine'")) << s.error();
  EXPECT_THAT(s.error(), HasSubstr("3 position and 3 rotation")) << s.error();
  // The hinge rig's leg has two rotation channels only.
  const motion::Motion hinge = HingeMotion();
  Expected<PostureSpace> h = PostureSpace::Create(hinge, hinge.skeleton.FindJoint("leg"), CanonicalFrame{}, 0, 10);
  ASSERT_FALSE(h.ok());
  EXPECT_THAT(h.error(), HasSubstr("'leg'")) << h.error();
}

TEST(PostureSpaceTest, FromPartsRejectsInconsistentParts) {
  const motion::Motion m = Walk();
  const int root = BodyRoot(m);
  Expected<PostureSpace> s = PostureSpace::Create(m, root, CanonicalFrame{}, 0, m.clip.num_frames);
  ASSERT_TRUE(s.ok()) << s.error();
  std::vector<Eigen::Matrix3d> refs;
  for (int i = 0; i < m.skeleton.num_joints(); ++i) refs.push_back(s->reference(i));
  const std::vector<double> statics = s->static_values();
  auto from = [&](int body_root, std::vector<Eigen::Matrix3d> r, std::vector<double> v) {
    return PostureSpace::FromParts(m.skeleton, m.source, body_root, std::move(r), std::move(v));
  };
  {
    Expected<PostureSpace> e = from(-1, refs, statics);
    ASSERT_FALSE(e.ok());
    EXPECT_THAT(e.error(), HasSubstr("body root")) << e.error();
  }
  {
    std::vector<Eigen::Matrix3d> short_refs(refs.begin(), refs.end() - 1);
    Expected<PostureSpace> e = from(root, short_refs, statics);
    ASSERT_FALSE(e.ok());
    EXPECT_THAT(e.error(), HasSubstr("references")) << e.error();
  }
  {
    std::vector<double> long_statics = statics;
    long_statics.push_back(0.0);
    Expected<PostureSpace> e = from(root, refs, long_statics);
    ASSERT_FALSE(e.ok());
    EXPECT_THAT(e.error(), HasSubstr("static values")) << e.error();
  }
  for (const Eigen::Matrix3d& bad : {Eigen::Matrix3d(2.0 * Eigen::Matrix3d::Identity()),
                                     Eigen::Matrix3d(-Eigen::Matrix3d::Identity()),  // a reflection
                                     Eigen::Matrix3d(Eigen::Matrix3d::Constant(std::nan("")))}) {
    std::vector<Eigen::Matrix3d> r = refs;
    r[3] = bad;
    Expected<PostureSpace> e = from(root, r, statics);
    ASSERT_FALSE(e.ok());
    EXPECT_THAT(e.error(), HasSubstr("not a rotation")) << e.error();
  }
  {
    Expected<PostureSpace> e = from(m.skeleton.FindJoint("LeftUpLeg"), refs, statics);
    ASSERT_FALSE(e.ok());
    EXPECT_THAT(e.error(), HasSubstr("'LeftUpLeg'")) << e.error();
  }
}

TEST(PostureSpaceTest, LayoutIsRootThenOneBlockPerJointBelowIt) {
  const motion::Motion m = Walk();
  const int root = BodyRoot(m);
  EXPECT_EQ(m.skeleton.joint(root).name, "Hips");
  Expected<PostureSpace> s = PostureSpace::Create(m, root, CanonicalFrame{}, 0, m.clip.num_frames);
  ASSERT_TRUE(s.ok()) << s.error();
  int rotating = 0;  // every joint of the walker but Hips has three rotation channels
  for (int i = 0; i < m.skeleton.num_joints(); ++i) rotating += (i != root && !m.skeleton.joint(i).end_site) ? 1 : 0;
  EXPECT_EQ(s->dimension(), 6 + 3 * rotating);
  EXPECT_EQ(s->body_root(), root);
  ASSERT_GE(s->blocks().size(), 2u);
  EXPECT_EQ(s->blocks()[0].kind, PostureBlock::Kind::kRootPosition);
  EXPECT_EQ(s->blocks()[0].column, 0);
  EXPECT_EQ(s->blocks()[1].kind, PostureBlock::Kind::kRootOrientation);
  EXPECT_EQ(s->blocks()[1].column, 3);
  int column = 6;
  for (size_t b = 2; b < s->blocks().size(); ++b) {
    EXPECT_EQ(s->blocks()[b].kind, PostureBlock::Kind::kJointRotation);
    EXPECT_EQ(s->blocks()[b].column, column);
    EXPECT_FALSE(m.skeleton.joint(s->blocks()[b].joint).end_site);
    column += 3;
  }
  EXPECT_EQ(column, s->dimension());
  EXPECT_EQ(static_cast<int>(s->static_values().size()), m.skeleton.num_channels());
  // References are rotations; postures about them are small (the walker's joints move well
  // under 90 deg from their mean).
  for (int i = 0; i < m.skeleton.num_joints(); ++i) {
    const Eigen::Matrix3d& R = s->reference(i);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  }
  const Eigen::MatrixXd p = s->FromFrames(m, 0, m.clip.num_frames, CanonicalFrame{}, 0.0);
  EXPECT_LT(p.rightCols(s->dimension() - 3).cwiseAbs().maxCoeff(), kPi / 2);
}

TEST(PostureSpaceTest, RoundTripIsExactOnTheWalker) {
  const motion::Motion m = Walk(1.75, 2, 30);
  // The walker's canonical frame (heading -Y in world) and an arbitrary one.
  CanonicalFrame canonical;
  canonical.yaw = -kPi / 2;
  CanonicalFrame arbitrary;
  arbitrary.yaw = 2.3;
  arbitrary.origin = Eigen::Vector3d(0.7, -1.2, 0.0);
  ExpectExactRoundTrip(m, canonical, motion::WalkStyle().speed_mps, 1e-9);
  ExpectExactRoundTrip(m, arbitrary, 0.4, 1e-9);
}

TEST(PostureSpaceTest, RoundTripIsExactBelowAStaticParentJoint) {
  const motion::Motion m = WithStaticParent(Walk());
  ASSERT_EQ(m.skeleton.joint(BodyRoot(m)).name, "Hips");
  CanonicalFrame frame;
  frame.yaw = 0.9;
  frame.origin = Eigen::Vector3d(0.3, 0.1, 0.0);
  ExpectExactRoundTrip(m, frame, 1.0, 1e-9);
}

TEST(PostureSpaceTest, RoundTripIsExactOnASharedClip) {
  const std::vector<std::string> clips = testing::SharedClipPaths();
  ASSERT_EQ(clips.size(), 28u);
  for (const std::string& path : {clips.front(), clips.back()}) {
    Expected<motion::Motion> m = motion::ReadMotion(path);
    ASSERT_TRUE(m.ok()) << m.error();
    // joint_Root is a static node above the body: Hips carries the root motion.
    EXPECT_EQ(m->skeleton.joint(0).name, "joint_Root");
    EXPECT_EQ(m->skeleton.joint(BodyRoot(*m)).name, "Hips");
    CanonicalFrame frame;
    frame.yaw = -1.0;
    frame.origin = Eigen::Vector3d(1.0, 2.0, 0.0);
    SCOPED_TRACE(path);
    ExpectExactRoundTrip(*m, frame, 1.1, 1e-9);
  }
}

TEST(PostureSpaceTest, SingleAxisChannelsAreUnwrappedAngles) {
  const motion::Motion m = HingeMotion();
  const int hinge = m.skeleton.FindJoint("hinge");
  Expected<PostureSpace> s = PostureSpace::Create(m, 0, CanonicalFrame{}, 0, m.clip.num_frames);
  ASSERT_TRUE(s.ok()) << s.error();
  // root 6 + hinge 1 + leg 2 single-channel angles.
  EXPECT_EQ(s->dimension(), 9);
  int hinge_column = -1;
  for (const PostureBlock& b : s->blocks()) {
    if (b.joint == hinge) {
      EXPECT_EQ(b.kind, PostureBlock::Kind::kChannelAngle);
      EXPECT_EQ(b.channel, m.skeleton.joint(hinge).first_channel);
      hinge_column = b.column;
    }
  }
  ASSERT_GE(hinge_column, 0);
  const Eigen::MatrixXd p = s->FromFrames(m, 0, m.clip.num_frames, CanonicalFrame{}, 0.8);
  // The clip's hinge angle wraps at pi; the posture's does not.
  for (int f = 1; f < m.clip.num_frames; ++f) EXPECT_LT(std::abs(p(f, hinge_column) - p(f - 1, hinge_column)), 0.5);
  EXPECT_NEAR(p(m.clip.num_frames - 1, hinge_column), 2.5 * (m.clip.num_frames - 1) * m.clip.frame_time, 1e-12);
  ExpectExactRoundTrip(m, CanonicalFrame{}, 0.8, 1e-9);
}

TEST(PostureSpaceTest, FromPartsRebuildsTheSameSpace) {
  const motion::Motion m = Walk();
  const int root = BodyRoot(m);
  CanonicalFrame frame;
  frame.yaw = -kPi / 2;
  Expected<PostureSpace> s = PostureSpace::Create(m, root, frame, 3, 20);
  ASSERT_TRUE(s.ok()) << s.error();
  std::vector<Eigen::Matrix3d> refs;
  for (int i = 0; i < m.skeleton.num_joints(); ++i) refs.push_back(s->reference(i));
  Expected<PostureSpace> t =
      PostureSpace::FromParts(s->skeleton(), s->source(), s->body_root(), refs, s->static_values());
  ASSERT_TRUE(t.ok()) << t.error();
  std::string why;
  EXPECT_TRUE(s->CompatibleWith(*t, &why)) << why;
  EXPECT_TRUE(t->CompatibleWith(*s, &why)) << why;
  EXPECT_EQ(t->dimension(), s->dimension());
  ASSERT_EQ(t->blocks().size(), s->blocks().size());
  for (size_t b = 0; b < s->blocks().size(); ++b) {
    EXPECT_EQ(t->blocks()[b].kind, s->blocks()[b].kind);
    EXPECT_EQ(t->blocks()[b].joint, s->blocks()[b].joint);
    EXPECT_EQ(t->blocks()[b].column, s->blocks()[b].column);
  }
  // Same postures out, same channels back.
  const Eigen::MatrixXd ps = s->FromFrames(m, 0, m.clip.num_frames, frame, 1.3);
  const Eigen::MatrixXd pt = t->FromFrames(m, 0, m.clip.num_frames, frame, 1.3);
  EXPECT_EQ(ps, pt);
  std::vector<double> cs(static_cast<size_t>(m.skeleton.num_channels())), ct(cs.size());
  s->ToChannels(ps.row(7).transpose(), 0.5, {}, cs);
  t->ToChannels(ps.row(7).transpose(), 0.5, {}, ct);
  EXPECT_EQ(cs, ct);
}

TEST(PostureSpaceTest, CompatibleWithNamesWhatDiffers) {
  const motion::Motion m = Walk();
  const int root = BodyRoot(m);
  Expected<PostureSpace> a = PostureSpace::Create(m, root, CanonicalFrame{}, 0, 20);
  Expected<PostureSpace> same = PostureSpace::Create(m, root, CanonicalFrame{}, 0, 20);
  Expected<PostureSpace> other_frames = PostureSpace::Create(m, root, CanonicalFrame{}, 10, 20);
  const motion::Motion small = Walk(1.5);
  Expected<PostureSpace> other_body = PostureSpace::Create(small, BodyRoot(small), CanonicalFrame{}, 0, 20);
  ASSERT_TRUE(a.ok() && same.ok() && other_frames.ok() && other_body.ok());
  std::string why;
  EXPECT_TRUE(a->CompatibleWith(*same, &why)) << why;
  why.clear();
  EXPECT_FALSE(a->CompatibleWith(*other_frames, &why));
  EXPECT_THAT(why, HasSubstr("reference rotation")) << why;
  why.clear();
  EXPECT_FALSE(a->CompatibleWith(*other_body, &why));
  EXPECT_FALSE(why.empty());
  EXPECT_FALSE(a->CompatibleWith(*other_body, nullptr));
}

TEST(PostureSpaceTest, CanonicalFrameMapsHeadingToPlusXAndOriginToZero) {
  CanonicalFrame frame;
  frame.yaw = 0.8;
  frame.origin = Eigen::Vector3d(2.0, -1.0, 0.0);
  const Eigen::Isometry3d X_CW = frame.X_CW();
  EXPECT_LT((X_CW * frame.origin).norm(), 1e-15);
  const Eigen::Vector3d heading(std::cos(0.8), std::sin(0.8), 0.0);
  EXPECT_LT((X_CW.linear() * heading - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  EXPECT_LT((X_CW.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(PostureSpaceTest, RotationLogAndExpAreInverse) {
  std::mt19937 engine(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  EXPECT_EQ(RotationExp(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
  EXPECT_LT(RotationLog(Eigen::Matrix3d::Identity()).norm(), 1e-15);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(engine), u(engine), u(engine)).normalized();
    for (double angle : {1e-9, 1e-4, 0.3, 1.5, 3.0, kPi - 1e-4}) {
      const Eigen::Vector3d v = angle * axis;
      const Eigen::Matrix3d R = RotationExp(v);
      ASSERT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
      ASSERT_NEAR(R.determinant(), 1.0, 1e-14);
      ASSERT_LT((RotationLog(R) - v).norm(), angle > 3.1 ? 1e-6 : 1e-12) << angle;
    }
    // Any rotation: the log has angle <= pi and maps back to it.
    const Eigen::Matrix3d R =
        motion::EulerToMatrix({2, 0, 1}, Eigen::Vector3d(kPi * u(engine), 0.5 * kPi * u(engine), kPi * u(engine)));
    const Eigen::Vector3d v = RotationLog(R);
    EXPECT_LE(v.norm(), kPi + 1e-12);
    EXPECT_LT((RotationExp(v) - R).cwiseAbs().maxCoeff(), 1e-12);
  }
  // RotationExp agrees with an axis rotation.
  EXPECT_LT((RotationExp(Eigen::Vector3d(0, 0, 0.7)) - motion::AxisRotation(2, 0.7)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(PostureSpaceTest, MeanRotationOfRotationsAboutACommonAxis) {
  EXPECT_EQ(MeanRotation({}), Eigen::Matrix3d::Identity());
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  auto about = [&](double angle) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); };
  // One rotation: itself.
  EXPECT_LT((MeanRotation({about(2.0)}) - about(2.0)).cwiseAbs().maxCoeff(), 1e-12);
  // Symmetric about an angle: that angle.
  EXPECT_LT((MeanRotation({about(0.4), about(1.0), about(0.7)}) - about(0.7)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((MeanRotation({about(-0.5), about(0.5)}) - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  // In general the chordal mean about one axis is the angle of the summed unit vectors.
  const std::vector<double> angles = {0.1, 0.9, 1.7, -0.4, 2.5};
  double s = 0, c = 0;
  std::vector<Eigen::Matrix3d> rotations;
  for (double a : angles) {
    s += std::sin(a);
    c += std::cos(a);
    rotations.push_back(about(a));
  }
  const Eigen::Matrix3d mean = MeanRotation(rotations);
  EXPECT_LT((mean - about(std::atan2(s, c))).cwiseAbs().maxCoeff(), 1e-12);
  // Left-invariant: rotating every sample rotates the mean.
  const Eigen::Matrix3d Q = motion::EulerToMatrix({0, 1, 2}, Eigen::Vector3d(0.4, -1.1, 2.0));
  std::vector<Eigen::Matrix3d> turned;
  for (const Eigen::Matrix3d& R : rotations) turned.push_back(Q * R);
  EXPECT_LT((MeanRotation(turned) - Q * mean).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace gaitspace::gait
