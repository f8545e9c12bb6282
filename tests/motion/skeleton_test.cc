#include "gaitspace/motion/skeleton.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gaitspace::motion {
namespace {

using ::testing::HasSubstr;

Joint MakeJoint(std::string name, int parent, std::vector<Channel> channels = {Channel::kZrotation}) {
  Joint j;
  j.name = std::move(name);
  j.parent = parent;
  j.channels = std::move(channels);
  return j;
}

TEST(SkeletonTest, RejectsInvalidHierarchies) {
  EXPECT_FALSE(Skeleton::Create({}).ok());
  EXPECT_FALSE(Skeleton::Create({MakeJoint("a", 0)}).ok());                        // self parent
  EXPECT_FALSE(Skeleton::Create({MakeJoint("a", -1), MakeJoint("a", 0)}).ok());    // duplicate
  EXPECT_FALSE(Skeleton::Create({MakeJoint("", -1)}).ok());                         // no name
  EXPECT_FALSE(Skeleton::Create({MakeJoint("a", -1, {Channel::kXrotation, Channel::kXrotation})}).ok());
  Joint site = MakeJoint("a_End", 0, {});
  site.end_site = true;
  EXPECT_FALSE(Skeleton::Create({MakeJoint("a", -1), site, MakeJoint("b", 1)}).ok());  // child of end site
  Joint root_site = site;
  root_site.parent = -1;
  EXPECT_FALSE(Skeleton::Create({root_site}).ok());
  Joint site_with_channels = site;
  site_with_channels.channels = {Channel::kXrotation};
  EXPECT_FALSE(Skeleton::Create({MakeJoint("a", -1), site_with_channels}).ok());
}

TEST(SkeletonTest, DuplicateNameErrorNamesTheJoint) {
  Expected<Skeleton> s = Skeleton::Create({MakeJoint("Hips", -1), MakeJoint("Hips", 0)});
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error(), HasSubstr("Hips"));
}

TEST(SkeletonTest, ChannelColumnsFollowFileOrder) {
  Joint site = MakeJoint("b_End", 1, {});
  site.end_site = true;
  Expected<Skeleton> s = Skeleton::Create(
      {MakeJoint("a", -1, {Channel::kXposition, Channel::kYposition, Channel::kZposition, Channel::kZrotation}),
       MakeJoint("b", 0, {Channel::kXrotation, Channel::kYrotation}), site, MakeJoint("c", 0)});
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(s->num_channels(), 7);
  EXPECT_EQ(s->joint(1).first_channel, 4);
  EXPECT_EQ(s->joint(3).first_channel, 6);
  EXPECT_EQ(s->FindJoint("c"), 3);
  EXPECT_EQ(s->FindJoint("b_End"), -1);  // end sites are not joints
  EXPECT_EQ(s->Children(0), (std::vector<int>{1, 3}));
}

TEST(SkeletonTest, SameAsIgnoresOffsetsThatPositionChannelsOverride) {
  Joint root = MakeJoint("root", -1, {Channel::kXposition, Channel::kYposition, Channel::kZposition, Channel::kZrotation});
  Joint child = MakeJoint("child", 0);
  child.offset = {1, 2, 3};
  Skeleton a = *Skeleton::Create({root, child});
  root.offset = {400, 0, -3};
  Skeleton b = *Skeleton::Create({root, child});
  EXPECT_TRUE(a.SameAs(b, 1e-9));
  child.offset = {1, 2, 3.5};
  Skeleton c = *Skeleton::Create({root, child});
  std::string why;
  EXPECT_FALSE(a.SameAs(c, 1e-9, &why));
  EXPECT_THAT(why, HasSubstr("child"));
}

TEST(SkeletonTest, ChannelNames) {
  Channel c;
  ASSERT_TRUE(ParseChannelName("Yrotation", &c));
  EXPECT_EQ(c, Channel::kYrotation);
  EXPECT_EQ(ChannelName(c), "Yrotation");
  EXPECT_FALSE(ParseChannelName("Wrotation", &c));
  EXPECT_FALSE(ParseChannelName("yrotation", &c));
}

}  // namespace
}  // namespace gaitspace::motion
