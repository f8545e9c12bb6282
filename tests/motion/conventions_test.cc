#include "gaitspace/motion/conventions.h"

#include <gtest/gtest.h>

#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/bvh_writer.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/motion.h"
#include "test_paths.h"

namespace gaitspace::motion {
namespace {

TEST(ConventionsTest, NamesParseCaseInsensitively) {
  LengthUnit u;
  EXPECT_TRUE(ParseLengthUnit("CM", &u));
  EXPECT_EQ(u, LengthUnit::kCentimetre);
  EXPECT_TRUE(ParseLengthUnit("in", &u));
  EXPECT_EQ(u, LengthUnit::kInch);
  EXPECT_FALSE(ParseLengthUnit("furlong", &u));
  UpAxis a;
  EXPECT_TRUE(ParseUpAxis("Z", &a));
  EXPECT_EQ(a, UpAxis::kZ);
  EXPECT_FALSE(ParseUpAxis("x", &a));
  EXPECT_NEAR(MetresPerUnit(LengthUnit::kCmu), 0.056444, 1e-6);
}

// A shared clip converted to every unit and up axis is detected as such when read back, and
// lands on the same world positions.
TEST(ConventionsTest, DetectsEveryUnitAndUpAxisOfARealClip) {
  const std::vector<std::string> clips = testing::SharedClipPaths();
  ASSERT_FALSE(clips.empty()) << "no shared clips in " << testing::SharedClipsDir();
  Expected<Motion> original = ReadMotion(clips.front());
  ASSERT_TRUE(original.ok()) << original.error();
  for (LengthUnit unit : {LengthUnit::kMetre, LengthUnit::kCentimetre, LengthUnit::kMillimetre, LengthUnit::kInch,
                          LengthUnit::kCmu}) {
    for (UpAxis up : {UpAxis::kY, UpAxis::kZ}) {
      SCOPED_TRACE(std::string(LengthUnitName(unit)) + " " + std::string(UpAxisName(up)));
      Expected<Motion> converted = ConvertConventions(*original, {unit, up});
      ASSERT_TRUE(converted.ok()) << converted.error();
      Expected<BvhDocument> doc = ParseBvh(FormatBvh(Denormalize(*converted)), "converted");
      ASSERT_TRUE(doc.ok()) << doc.error();
      const Motion back = Normalize(std::move(doc).value());
      EXPECT_EQ(back.source.unit, unit);
      EXPECT_EQ(back.source.up, up);
      EXPECT_TRUE(back.source.unit_detected && back.source.up_detected);
      Eigen::Matrix3Xd pa, pb;
      for (int f = 0; f < original->clip.num_frames; f += 17) {
        ComputeWorldPositions(original->skeleton, original->clip.frame(f), original->X_WS(), &pa);
        ComputeWorldPositions(back.skeleton, back.clip.frame(f), back.X_WS(), &pb);
        ASSERT_LT((pa - pb).cwiseAbs().maxCoeff(), 1e-6) << "frame " << f;
      }
    }
  }
}

TEST(ConventionsTest, OverridesWinOverDetection) {
  const std::vector<std::string> clips = testing::SharedClipPaths();
  ASSERT_FALSE(clips.empty());
  ConventionOptions o;
  o.unit = LengthUnit::kMillimetre;
  o.up = UpAxis::kZ;
  Expected<Motion> m = ReadMotion(clips.front(), o);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->source.unit, LengthUnit::kMillimetre);
  EXPECT_EQ(m->source.up, UpAxis::kZ);
  EXPECT_FALSE(m->source.unit_detected);
  EXPECT_FALSE(m->source.up_detected);
}

TEST(ConventionsTest, ChangingUpNeedsFullRootChannels) {
  Joint root{"root", -1, {0, 0, 0}, {Channel::kXposition, Channel::kZrotation}};
  Motion m;
  m.skeleton = *Skeleton::Create({root});
  m.clip.frame_time = 0.1;
  m.clip.num_channels = 2;
  m.source = {LengthUnit::kMetre, UpAxis::kY};
  EXPECT_FALSE(ConvertConventions(m, {LengthUnit::kMetre, UpAxis::kZ}).ok());
  EXPECT_TRUE(ConvertConventions(m, {LengthUnit::kCentimetre, UpAxis::kY}).ok());
}

}  // namespace
}  // namespace gaitspace::motion
