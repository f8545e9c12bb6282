// crowd_walk.h and plausible_blends.h (no OpenGL): the crowd's bones are its characters' joints
// (one bone per joint below the body root), the same for the same time, moving with it, kept
// within half the block's depth of the crowd's middle, beside the humanoid's line when asked,
// coloured by blend; bad options and blends are refused. The blend search takes the average
// first and honours its limits.
#include "gaitspace/render/crowd_walk.h"

#include <cmath>
#include <set>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "controllers/subject.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/render/plausible_blends.h"
#include "walks.h"

namespace gaitspace::render {
namespace {

using ::testing::HasSubstr;

const gait::GaitSet& Walkers() {
  static const gait::GaitSet* set = [] {
    auto* s = new gait::GaitSet;
    for (const char* name : {"normal", "tired", "brisk"}) {
      gait::GaitFitOptions o;
      o.name = name;
      o.space = s->space;
      Expected<gait::GaitModel> g = gait::FitGait(testing::Walk(*motion::WalkStyleByName(name), 4, 30), o);
      EXPECT_TRUE(g.ok()) << g.error();
      EXPECT_TRUE(s->Add(std::move(g).value()).ok());
    }
    return s;
  }();
  return *set;
}

const std::vector<std::vector<double>> kBlends = {{0, 0, 0}, {0.5, 0.5, 0}, {0, -0.3, 1.2}};

TEST(CrowdWalkTest, RefusesBadOptionsAndBlends) {
  CrowdWalkOptions o;
  o.characters = 0;
  Expected<CrowdWalk> w = CrowdWalk::Create(Walkers(), kBlends, o);
  ASSERT_FALSE(w.ok());
  EXPECT_THAT(w.error(), HasSubstr("characters"));
  o = CrowdWalkOptions{};
  o.spacing_m = 0;
  EXPECT_FALSE(CrowdWalk::Create(Walkers(), kBlends, o).ok());
  o = CrowdWalkOptions{};
  o.beside_m = -1;
  EXPECT_FALSE(CrowdWalk::Create(Walkers(), kBlends, o).ok());
  EXPECT_FALSE(CrowdWalk::Create(Walkers(), {}, CrowdWalkOptions{}).ok());
  Expected<CrowdWalk> wrong = CrowdWalk::Create(Walkers(), {{0.5, 0.5}}, CrowdWalkOptions{});
  ASSERT_FALSE(wrong.ok());
  EXPECT_THAT(wrong.error(), HasSubstr("blend 0"));
}

TEST(CrowdWalkTest, BonesAreTheJointsOfEveryCharacterKeptTogetherAndBeside) {
  CrowdWalkOptions o;
  o.characters = 90;
  o.beside_m = 1.0;
  o.floor_z_m = 0.25;
  Expected<CrowdWalk> w = CrowdWalk::Create(Walkers(), kBlends, o);
  ASSERT_TRUE(w.ok()) << w.error();
  EXPECT_EQ(w->num_blends(), 3);
  for (int c = 0; c < 90; ++c) ASSERT_GE(w->crowd().shared_of(c), 1) << "character " << c << " is not on a blend's shared series";
  Expected<gait::CrowdJoints> joints = gait::CrowdJoints::Create(*Walkers().space, w->crowd());
  ASSERT_TRUE(joints.ok());
  const size_t per = static_cast<size_t>(joints->num_joints() - 1);
  std::vector<BoneInstance> a, again, later;
  ASSERT_TRUE(w->Bones(3.0, &a).ok());
  ASSERT_TRUE(w->Bones(3.0, &again).ok());
  ASSERT_TRUE(w->Bones(40.0, &later).ok());
  ASSERT_EQ(a.size(), 90 * per);
  ASSERT_EQ(again.size(), a.size());
  EXPECT_EQ(0, std::memcmp(a.data(), again.data(), a.size() * sizeof(BoneInstance)));
  std::set<std::array<float, 3>> colours;
  for (double t : {3.0, 40.0}) {
    const std::vector<BoneInstance>& bones = t < 10 ? a : later;
    const Eigen::Vector3d centre = w->Centre(t);
    EXPECT_NEAR(centre.z(), 0.25 + 0.9, 0.2);  // hip height above the floor
    for (int c = 0; c < 90; ++c) {
      const BoneInstance& first = bones[static_cast<size_t>(c) * per];  // from the body root
      // Kept within half the depth of the middle (and a stride of slack for the pose).
      EXPECT_LT(std::abs(first.a[0] - centre.x()), 0.5 * w->extent_m() + 1.0) << "t " << t << " character " << c;
      EXPECT_LT(first.a[1], -1.0 + 0.3) << "the block is beside the humanoid's line (y < -1 m)";
      EXPECT_GT(first.a[2], 0.25 + 0.5);
      colours.insert({first.rgba[0], first.rgba[1], first.rgba[2]});
    }
  }
  EXPECT_EQ(colours.size(), 3u);
  // The crowd walks: 37 s later its middle is ~40 m on.
  EXPECT_GT(w->Centre(40.0).x() - w->Centre(3.0).x(), 30.0);
}

TEST(PlausibleBlendsTest, TheAverageFirstAndTheLimitsHeld) {
  Expected<controllers::Subject> s = controllers::Subject::FromSet(Walkers(), {}, "walkers");
  ASSERT_TRUE(s.ok()) << s.error();
  PlausibleBlendOptions o;
  o.count = 1;
  o.tries = 1;
  int calls = 0;
  Expected<PlausibleBlends> b = FindPlausibleBlends(*s, o, [&](int tried, int found) {
    ++calls;
    EXPECT_EQ(tried, 1);
    EXPECT_EQ(found, 1);
  });
  ASSERT_TRUE(b.ok()) << b.error();
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(b->tried, 1);
  ASSERT_EQ(b->weights.size(), 1u);
  EXPECT_EQ(b->weights[0], std::vector<double>(3, 0.0));  // the average
  o.tries = 0;
  EXPECT_FALSE(FindPlausibleBlends(*s, o).ok());
  o = PlausibleBlendOptions{};
  o.lo = 2, o.hi = 1;
  EXPECT_FALSE(FindPlausibleBlends(*s, o).ok());
}

}  // namespace
}  // namespace gaitspace::render
