// The humanoid builder: invalid inputs first, then MuJoCo's forward kinematics against ours on
// every shared clip and other rigs, masses, torque limits, collision filtering and soles.
#include "gaitspace/physics/humanoid.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <map>
#include <set>

#include "gaitspace/gait/posture_space.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/procedural_walker.h"
#include "rerig.h"
#include "test_paths.h"

namespace gaitspace::physics {
namespace {

using ::testing::HasSubstr;

// Fails the test on any MuJoCo warning raised since the data was made.
void ExpectNoWarnings(const mjData* d) {
  for (int i = 0; i < mjNWARNING; ++i) EXPECT_EQ(d->warning[i].number, 0) << "MuJoCo warning " << i;
}

std::vector<Eigen::Matrix3d> Identity(const motion::Motion& m) {
  return std::vector<Eigen::Matrix3d>(static_cast<size_t>(m.skeleton.num_joints()), Eigen::Matrix3d::Identity());
}

// Per-joint mean local rotation, as PostureSpace uses (exercises R_ref != I).
std::vector<Eigen::Matrix3d> MeanReferences(const motion::Motion& m) {
  std::vector<Eigen::Matrix3d> out;
  for (const motion::Joint& j : m.skeleton.joints()) {
    std::vector<Eigen::Matrix3d> rs;
    for (int f = 0; f < m.clip.num_frames; f += 5) rs.push_back(motion::LocalTransform(j, m.clip.frame(f)).linear());
    out.push_back(gait::MeanRotation(rs));
  }
  return out;
}

motion::Motion Walk() {
  motion::WalkOptions o;
  o.cycles = 2;
  return *motion::SynthesizeWalk(o);
}

struct Built {
  Humanoid h;
  MjModelPtr m;
};

Built Build(const motion::Motion& motion, const std::vector<Eigen::Matrix3d>& refs) {
  Expected<Humanoid> h = BuildHumanoid(motion, refs, {});
  EXPECT_TRUE(h.ok()) << h.error();
  if (!h.ok()) return {};
  Expected<MjModelPtr> m = LoadModel(*h);
  EXPECT_TRUE(m.ok()) << m.error();
  if (!m.ok()) return {};
  return {std::move(h).value(), std::move(m).value()};
}

// Max distance between MuJoCo's body/site positions and motion FK over frames (every `step`-th).
double MaxFkError(const Built& b, const motion::Motion& motion, int step) {
  MjDataPtr d(mj_makeData(b.m.get()));
  Eigen::Matrix3Xd p_WJ;
  double worst = 0.0;
  for (int f = 0; f < motion.clip.num_frames; f += step) {
    PoseToQpos(b.h, b.m.get(), motion.clip.frame(f), motion.X_WS(), d->qpos);
    mj_kinematics(b.m.get(), d.get());
    motion::ComputeWorldPositions(motion.skeleton, motion.clip.frame(f), motion.X_WS(), &p_WJ);
    for (int j = 0; j < motion.skeleton.num_joints(); ++j) {
      const HumanoidJoint& hj = b.h.joints[static_cast<size_t>(j)];
      const double* x = nullptr;
      if (hj.kind == JointKind::kEndSite) {
        x = d->site_xpos + 3 * hj.site_id;
      } else if (hj.kind != JointKind::kNone) {
        x = d->xpos + 3 * hj.body_id;
      } else {
        continue;
      }
      worst = std::max(worst, (Eigen::Vector3d(x[0], x[1], x[2]) - p_WJ.col(j)).norm());
    }
  }
  ExpectNoWarnings(d.get());
  return worst;
}

// World position of a sole point after mj_kinematics.
Eigen::Vector3d SoleWorld(const mjData* d, const SolePoint& s) {
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * s.body_id);
  return Eigen::Vector3d(d->xpos[3 * s.body_id], d->xpos[3 * s.body_id + 1], d->xpos[3 * s.body_id + 2]) + R * s.p_BP;
}

std::vector<motion::Motion> SharedClips() {
  std::vector<motion::Motion> out;
  for (const std::string& path : testing::SharedClipPaths()) {
    Expected<motion::Motion> m = motion::ReadMotion(path);
    EXPECT_TRUE(m.ok()) << m.error();
    if (m.ok()) out.push_back(std::move(m).value());
  }
  return out;
}

const std::vector<motion::Motion>& Clips() {
  static const std::vector<motion::Motion> clips = SharedClips();
  return clips;
}

TEST(HumanoidOptions, RejectsEveryInvalidField) {
  EXPECT_TRUE(HumanoidOptions().IsValid(nullptr));
  std::string why;
  auto bad = [&](auto mutate) {
    HumanoidOptions o;
    mutate(o);
    return !o.IsValid(&why);
  };
  EXPECT_TRUE(bad([](HumanoidOptions& o) { o.total_mass_kg = 0; }));
  EXPECT_THAT(why, HasSubstr("total_mass_kg"));
  EXPECT_TRUE(bad([](HumanoidOptions& o) { o.total_mass_kg = NAN; }));
  EXPECT_TRUE(bad([](HumanoidOptions& o) { o.timestep_s = 0; }));
  EXPECT_TRUE(bad([](HumanoidOptions& o) { o.timestep_s = 0.1; }));
  EXPECT_TRUE(bad([](HumanoidOptions& o) { o.friction = -1; }));
  EXPECT_TRUE(bad([](HumanoidOptions& o) { o.armature = -0.1; }));
  EXPECT_TRUE(bad([](HumanoidOptions& o) { o.damping = INFINITY; }));
  EXPECT_TRUE(bad([](HumanoidOptions& o) { o.gravity = -9.81; }));
  HumanoidOptions o;
  o.friction = 0;
  const motion::Motion walk = Walk();
  Expected<Humanoid> h = BuildHumanoid(walk, Identity(walk), o);
  ASSERT_FALSE(h.ok());
  EXPECT_THAT(h.error(), HasSubstr("friction")) << h.error();
}

TEST(BuildHumanoid, RejectsBadReferencesAndSamples) {
  const motion::Motion walk = Walk();
  std::vector<Eigen::Matrix3d> refs = Identity(walk);
  refs.pop_back();
  Expected<Humanoid> h = BuildHumanoid(walk, refs, {});
  ASSERT_FALSE(h.ok());
  EXPECT_THAT(h.error(), HasSubstr("reference rotations for a skeleton of")) << h.error();

  refs = Identity(walk);
  refs[3] *= 2.0;
  h = BuildHumanoid(walk, refs, {});
  ASSERT_FALSE(h.ok());
  EXPECT_THAT(h.error(), HasSubstr("not a rotation")) << h.error();

  motion::Motion empty = walk;
  empty.clip.num_frames = 0;
  empty.clip.values.clear();
  EXPECT_FALSE(BuildHumanoid(empty, Identity(walk), {}).ok());

  motion::Motion nan = walk;
  nan.clip.values[10] = NAN;
  EXPECT_FALSE(BuildHumanoid(nan, Identity(walk), {}).ok());
}

TEST(SegmentTable, FractionsSumToOneAndLimitsArePositive) {
  double sum = 0.0;
  for (int c = 0; c < kNumSegmentClasses; ++c) {
    sum += SegmentMassFraction(static_cast<SegmentClass>(c)) * SegmentCount(static_cast<SegmentClass>(c));
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_EQ(TorqueLimitPerKg(JointClass::kRoot), 0.0);
  for (int c = 1; c < kNumJointClasses; ++c) EXPECT_GT(TorqueLimitPerKg(static_cast<JointClass>(c)), 0.0);
}

TEST(Humanoid, SharedClipsKinematicsMatchOnEveryFrame) {
  ASSERT_EQ(Clips().size(), 28u) << "shared clips missing from " << testing::SharedClipsDir();
  double worst = 0.0;
  for (size_t i = 0; i < Clips().size(); ++i) {
    const motion::Motion& clip = Clips()[i];
    const Built b = Build(clip, i % 2 == 0 ? MeanReferences(clip) : Identity(clip));
    ASSERT_TRUE(b.m) << testing::SharedClipPaths()[i];
    worst = std::max(worst, MaxFkError(b, clip, 1));
  }
  std::printf("shared clips: max |MuJoCo FK - motion FK| = %.3g m\n", worst);
  EXPECT_LT(worst, 1e-3);
}

TEST(Humanoid, OtherRigsKinematicsMatch) {
  const motion::Motion walk = Walk();
  const std::vector<std::pair<const char*, motion::Motion>> rigs = {
      {"walker", walk}, {"cmu", testing::CmuLikeRig(walk)}, {"nineteen", testing::NineteenJointRig(walk)}};
  for (const auto& [name, rig] : rigs) {
    for (const auto& refs : {Identity(rig), MeanReferences(rig)}) {
      const Built b = Build(rig, refs);
      ASSERT_TRUE(b.m) << name;
      EXPECT_LT(MaxFkError(b, rig, 1), 1e-6) << name;
      EXPECT_EQ(b.h.soles[0].size(), std::string(name) == "nineteen" ? 4u : 8u) << name;
    }
  }
}

void ExpectMassesAsTable(const Humanoid& h, const mjModel* m, const char* rig);

// The walker with some channels dropped: `keep` maps joint names to the channels they keep.
motion::Motion DropChannels(const motion::Motion& in, const std::map<std::string, std::vector<motion::Channel>>& keep) {
  std::vector<motion::Joint> joints = in.skeleton.joints();
  std::vector<int> source_columns;
  for (motion::Joint& j : joints) {
    const auto it = keep.find(j.name);
    std::vector<motion::Channel> channels;
    for (size_t k = 0; k < j.channels.size(); ++k) {
      if (it != keep.end() && std::find(it->second.begin(), it->second.end(), j.channels[k]) == it->second.end()) continue;
      channels.push_back(j.channels[k]);
      source_columns.push_back(j.first_channel + static_cast<int>(k));
    }
    j.channels = channels;
  }
  motion::Motion out = in;
  out.skeleton = *motion::Skeleton::Create(joints);
  out.clip.num_channels = out.skeleton.num_channels();
  out.clip.values.clear();
  for (int f = 0; f < in.clip.num_frames; ++f) {
    for (int c : source_columns) out.clip.values.push_back(in.clip.at(f, c));
  }
  return out;
}

TEST(Humanoid, HingeAndFixedJointsMatch) {
  using motion::Channel;
  const motion::Motion rig = DropChannels(Walk(), {{"LeftLeg", {Channel::kXrotation}},
                                                   {"RightLeg", {Channel::kZrotation, Channel::kXrotation}},
                                                   {"LeftHand", {}}});
  const Built b = Build(rig, MeanReferences(rig));
  ASSERT_TRUE(b.m);
  EXPECT_EQ(b.h.joints[static_cast<size_t>(rig.skeleton.FindJoint("LeftLeg"))].kind, JointKind::kHinge);
  EXPECT_EQ(b.h.joints[static_cast<size_t>(rig.skeleton.FindJoint("RightLeg"))].num_dofs, 2);
  EXPECT_EQ(b.h.joints[static_cast<size_t>(rig.skeleton.FindJoint("LeftHand"))].kind, JointKind::kFixed);
  EXPECT_LT(MaxFkError(b, rig, 1), 1e-6);
  ExpectMassesAsTable(b.h, b.m.get(), "hinges");
  std::vector<double> q(static_cast<size_t>(b.m->nq));
  PoseToQpos(b.h, b.m.get(), rig.clip.frame(7), rig.X_WS(), q.data());
  std::vector<double> channels(rig.clip.frame(0).begin(), rig.clip.frame(0).end());
  ASSERT_TRUE(QposToPose(b.h, b.m.get(), q.data(), rig.X_WS(), channels));
  for (size_t c = 0; c < channels.size(); ++c) {
    EXPECT_NEAR(std::remainder(channels[c] - rig.clip.frame(7)[c], 2 * M_PI), 0.0, 1e-7) << c;
  }
}

TEST(Humanoid, SharedRigLayout) {
  ASSERT_FALSE(Clips().empty());
  const Built b = Build(Clips()[0], Identity(Clips()[0]));
  ASSERT_TRUE(b.m);
  // 21 simulated joints: a free root (Hips) and 20 balls; joint_Root is folded into the root.
  EXPECT_EQ(b.h.joints[0].kind, JointKind::kNone);
  EXPECT_EQ(b.h.joints[1].kind, JointKind::kFree);
  EXPECT_EQ(b.m->nq, 7 + 4 * 20);
  EXPECT_EQ(b.m->nv, 6 + 3 * 20);
  EXPECT_EQ(b.h.floor_height_m, 0.0);
  std::printf("shared rig: nq %d nv %d nbody %d\n", b.m->nq, b.m->nv, b.m->nbody);
  for (int i = 1; i < b.h.nbody; ++i) {
    std::printf("  %-12s %-12s %6.3f kg\n", b.h.bodies[static_cast<size_t>(i)].name.c_str(),
                std::string(SegmentClassName(b.h.bodies[static_cast<size_t>(i)].segment)).c_str(),
                b.h.bodies[static_cast<size_t>(i)].mass_kg);
  }
}

// Masses: the total and every segment class's share, as the table says.
void ExpectMassesAsTable(const Humanoid& h, const mjModel* m, const char* rig) {
  std::vector<double> per_class(kNumSegmentClasses, 0.0);
  double total = 0.0;
  for (int b = 1; b < h.nbody; ++b) {
    EXPECT_GT(m->body_mass[b], 0.0) << rig << " " << h.bodies[static_cast<size_t>(b)].name;
    EXPECT_NEAR(m->body_mass[b], h.bodies[static_cast<size_t>(b)].mass_kg, 1e-9);
    per_class[static_cast<size_t>(h.bodies[static_cast<size_t>(b)].segment)] += m->body_mass[b];
    total += m->body_mass[b];
  }
  EXPECT_NEAR(total, h.total_mass_kg, 1e-9) << rig;
  auto share = [&](SegmentClass c) { return per_class[static_cast<size_t>(c)] / h.total_mass_kg; };
  auto table = [](SegmentClass c) { return SegmentMassFraction(c) * SegmentCount(c); };
  const double trunk = share(SegmentClass::kLowerTrunk) + share(SegmentClass::kMiddleTrunk) + share(SegmentClass::kUpperTrunk);
  EXPECT_NEAR(trunk, table(SegmentClass::kLowerTrunk) + table(SegmentClass::kMiddleTrunk) + table(SegmentClass::kUpperTrunk), 1e-12) << rig;
  for (SegmentClass c : {SegmentClass::kHead, SegmentClass::kUpperArm, SegmentClass::kForearm, SegmentClass::kHand,
                         SegmentClass::kThigh, SegmentClass::kShank, SegmentClass::kFoot}) {
    EXPECT_NEAR(share(c), table(c), 1e-12) << rig << " " << SegmentClassName(c);
  }
  // Sides: each limb segment is split equally between left and right.
  double left = 0.0, right = 0.0;
  for (int b = 1; b < h.nbody; ++b) {
    const HumanoidBody& body = h.bodies[static_cast<size_t>(b)];
    if (body.segment == SegmentClass::kThigh) (body.side == Side::kLeft ? left : right) += body.mass_kg;
  }
  EXPECT_NEAR(left, right, 1e-12) << rig;
}

TEST(Humanoid, MassesAsSpecified) {
  ASSERT_FALSE(Clips().empty());
  const motion::Motion walk = Walk();
  const std::vector<std::pair<const char*, motion::Motion>> rigs = {
      {"shared", Clips()[0]}, {"walker", walk}, {"cmu", testing::CmuLikeRig(walk)},
      {"nineteen", testing::NineteenJointRig(walk)}};
  for (const auto& [name, rig] : rigs) {
    const Built b = Build(rig, Identity(rig));
    ASSERT_TRUE(b.m) << name;
    ExpectMassesAsTable(b.h, b.m.get(), name);
  }
  HumanoidOptions heavy;
  heavy.total_mass_kg = 95;
  Expected<Humanoid> h = BuildHumanoid(walk, Identity(walk), heavy);
  ASSERT_TRUE(h.ok());
  Expected<MjModelPtr> m = LoadModel(*h);
  ASSERT_TRUE(m.ok()) << m.error();
  ExpectMassesAsTable(*h, m->get(), "walker 95 kg");
}

TEST(Humanoid, TorqueLimitsPerJointClass) {
  ASSERT_FALSE(Clips().empty());
  const motion::Motion walk = Walk();
  for (const motion::Motion* rig : {&Clips()[0], &walk}) {
    const Built b = Build(*rig, Identity(*rig));
    ASSERT_TRUE(b.m);
    ASSERT_EQ(static_cast<int>(b.h.dofs.size()), b.m->nv);
    std::set<JointClass> seen;
    for (int i = 0; i < b.m->nv; ++i) {
      const HumanoidDof& dof = b.h.dofs[static_cast<size_t>(i)];
      seen.insert(dof.joint_class);
      if (i < 6) {
        EXPECT_EQ(dof.joint_class, JointClass::kRoot);
        EXPECT_EQ(dof.torque_limit_nm, 0.0);
      } else {
        EXPECT_GT(dof.torque_limit_nm, 0.0) << i;
        EXPECT_DOUBLE_EQ(dof.torque_limit_nm, TorqueLimitPerKg(dof.joint_class) * b.h.total_mass_kg);
      }
    }
    // Both rigs have every joint class.
    EXPECT_EQ(seen.size(), static_cast<size_t>(kNumJointClasses));
    // The knees are the shanks' joints.
    for (const HumanoidDof& dof : b.h.dofs) {
      if (dof.joint_class == JointClass::kKnee) {
        EXPECT_EQ(b.h.topology.segment[static_cast<size_t>(dof.joint)], SegmentClass::kShank);
      }
    }
  }
}

TEST(Humanoid, OnlyFeetCollideWithTheFloor) {
  ASSERT_FALSE(Clips().empty());
  const motion::Motion& clip = Clips()[0];
  const Built b = Build(clip, Identity(clip));
  ASSERT_TRUE(b.m);
  const mjModel* m = b.m.get();
  const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  int sole_geoms = 0;
  for (int g1 = 0; g1 < m->ngeom; ++g1) {
    const bool sole1 = m->geom_type[g1] == mjGEOM_BOX;
    sole_geoms += sole1 ? 1 : 0;
    for (int g2 = g1 + 1; g2 < m->ngeom; ++g2) {
      const bool can = (m->geom_contype[g1] & m->geom_conaffinity[g2]) || (m->geom_contype[g2] & m->geom_conaffinity[g1]);
      const bool sole2 = m->geom_type[g2] == mjGEOM_BOX;
      const bool foot_floor = (g1 == floor && sole2) || (g2 == floor && sole1);
      EXPECT_EQ(can, foot_floor) << "geoms " << g1 << " " << g2;
    }
  }
  EXPECT_EQ(sole_geoms, 4);
  // In every frame, MuJoCo finds contacts only between the floor and sole boxes.
  MjDataPtr d(mj_makeData(m));
  int contacts = 0;
  for (int f = 0; f < clip.clip.num_frames; f += 3) {
    PoseToQpos(b.h, m, clip.clip.frame(f), clip.X_WS(), d->qpos);
    mj_fwdPosition(m, d.get());
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      EXPECT_TRUE((con.geom1 == floor) != (con.geom2 == floor));
      EXPECT_EQ(m->geom_type[con.geom1 == floor ? con.geom2 : con.geom1], mjGEOM_BOX);
    }
    contacts += d->ncon;
  }
  EXPECT_GT(contacts, 0);
  ExpectNoWarnings(d.get());
}

TEST(Humanoid, SolesTouchTheFloorInStance) {
  ASSERT_EQ(Clips().size(), 28u);
  double worst_stance = 0.0, deepest = 0.0;
  for (const motion::Motion& clip : Clips()) {
    const Built b = Build(clip, Identity(clip));
    ASSERT_TRUE(b.m);
    MjDataPtr d(mj_makeData(b.m.get()));
    for (int k = 0; k < 2; ++k) {
      PoseToQpos(b.h, b.m.get(), clip.clip.frame(b.h.stance_frames[static_cast<size_t>(k)]), clip.X_WS(), d->qpos);
      mj_kinematics(b.m.get(), d.get());
      double lowest = INFINITY;
      for (const SolePoint& s : b.h.soles[static_cast<size_t>(k)]) lowest = std::min(lowest, SoleWorld(d.get(), s).z());
      worst_stance = std::max(worst_stance, std::abs(lowest - b.h.floor_height_m));
    }
    // Over the whole clip, no sole point sinks far below the floor.
    for (int f = 0; f < clip.clip.num_frames; f += 2) {
      PoseToQpos(b.h, b.m.get(), clip.clip.frame(f), clip.X_WS(), d->qpos);
      mj_kinematics(b.m.get(), d.get());
      for (const auto& sole : b.h.soles) {
        for (const SolePoint& s : sole) deepest = std::max(deepest, b.h.floor_height_m - SoleWorld(d.get(), s).z());
      }
    }
    ExpectNoWarnings(d.get());
  }
  std::printf("shared clips: stance sole height error %.3g m, deepest sole point %.3g m below the floor\n",
              worst_stance, deepest);
  EXPECT_LT(worst_stance, 0.01);
  EXPECT_LT(deepest, 0.03);
}

TEST(Humanoid, LeftAndRightFeetAreOnTheirSides) {
  const motion::Motion walk = Walk();
  const Built b = Build(walk, Identity(walk));
  ASSERT_TRUE(b.m);
  EXPECT_EQ(walk.skeleton.joint(b.h.topology.feet[0].ankle).name, "LeftFoot");
  EXPECT_EQ(walk.skeleton.joint(b.h.topology.feet[1].ankle).name, "RightFoot");
  EXPECT_EQ(walk.skeleton.joint(b.h.topology.feet[0].toe).name, "LeftToeBase");
  EXPECT_EQ(b.h.topology.segment[static_cast<size_t>(walk.skeleton.FindJoint("LeftForeArm"))], SegmentClass::kForearm);
  EXPECT_EQ(b.h.topology.side[static_cast<size_t>(walk.skeleton.FindJoint("LeftForeArm"))], Side::kLeft);
  EXPECT_EQ(b.h.topology.segment[static_cast<size_t>(walk.skeleton.FindJoint("Head"))], SegmentClass::kHead);
}

TEST(Humanoid, QposToPoseInvertsPoseToQpos) {
  ASSERT_FALSE(Clips().empty());
  const motion::Motion walk = Walk();
  for (const motion::Motion* rig : {&Clips()[0], &walk}) {
    const Built b = Build(*rig, MeanReferences(*rig));
    ASSERT_TRUE(b.m);
    std::vector<double> q(static_cast<size_t>(b.m->nq)), q2(q.size());
    for (int f = 0; f < rig->clip.num_frames; f += 11) {
      PoseToQpos(b.h, b.m.get(), rig->clip.frame(f), rig->X_WS(), q.data());
      std::vector<double> channels(rig->clip.frame(f).begin(), rig->clip.frame(f).end());
      ASSERT_TRUE(QposToPose(b.h, b.m.get(), q.data(), rig->X_WS(), channels));
      for (size_t c = 0; c < channels.size(); ++c) {
        EXPECT_NEAR(std::remainder(channels[c] - rig->clip.frame(f)[c], 2 * M_PI), 0.0, 1e-7) << "channel " << c;
      }
      PoseToQpos(b.h, b.m.get(), channels, rig->X_WS(), q2.data());
      for (size_t i = 0; i < q.size(); ++i) EXPECT_NEAR(q[i], q2[i], 1e-9);
    }
  }
}

TEST(Humanoid, LoadModelReportsMuJoCoErrors) {
  const motion::Motion walk = Walk();
  Expected<Humanoid> h = BuildHumanoid(walk, Identity(walk), {});
  ASSERT_TRUE(h.ok());
  h->mjcf = "<mujoco><worldbody><body><geom type=\"sphere\"/></body></worldbody></mujoco>";
  Expected<MjModelPtr> m = LoadModel(*h);
  ASSERT_FALSE(m.ok());
  h->mjcf = "<mujoco><bad";
  m = LoadModel(*h);
  ASSERT_FALSE(m.ok());
  EXPECT_THAT(m.error(), HasSubstr("MuJoCo rejected")) << m.error();
}

TEST(Humanoid, StandsStillForAStepWithoutWarnings) {
  // A property, not a number: stepping the model from a stance pose stays finite.
  const motion::Motion walk = Walk();
  const Built b = Build(walk, Identity(walk));
  ASSERT_TRUE(b.m);
  MjDataPtr d(mj_makeData(b.m.get()));
  PoseToQpos(b.h, b.m.get(), walk.clip.frame(0), walk.X_WS(), d->qpos);
  for (int i = 0; i < 100; ++i) mj_step(b.m.get(), d.get());
  for (int i = 0; i < b.m->nq; ++i) EXPECT_TRUE(std::isfinite(d->qpos[i]));
  ExpectNoWarnings(d.get());
}

}  // namespace
}  // namespace gaitspace::physics
