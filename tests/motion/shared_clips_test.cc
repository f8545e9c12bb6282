// Every shared real clip: read -> write -> read is exact, and the clip is physically sane once
// normalised. The clips are required: a missing folder fails here.
#include <gtest/gtest.h>

#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/bvh_writer.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/motion.h"
#include "edits.h"
#include "test_paths.h"

namespace gaitspace::motion {
namespace {

TEST(SharedClipsTest, AllTwentyEightClipsArePresent) {
  EXPECT_EQ(testing::SharedClipPaths().size(), 28u) << "shared clips missing from " << testing::SharedClipsDir();
}

TEST(SharedClipsTest, RoundTripIsExactWithinATenthOfAMillimetre) {
  for (const std::string& path : testing::SharedClipPaths()) {
    SCOPED_TRACE(path);
    Expected<Motion> a = ReadMotion(path);
    ASSERT_TRUE(a.ok()) << a.error();
    Expected<BvhDocument> doc = ParseBvh(FormatBvh(Denormalize(*a)), "rewritten");
    ASSERT_TRUE(doc.ok()) << doc.error();
    const Motion b = Normalize(std::move(doc).value());
    EXPECT_EQ(b.source.unit, a->source.unit);
    EXPECT_EQ(b.source.up, a->source.up);
    ASSERT_EQ(a->clip.values.size(), b.clip.values.size());
    double worst_value = 0.0;
    for (size_t i = 0; i < a->clip.values.size(); ++i) {
      worst_value = std::max(worst_value, std::abs(a->clip.values[i] - b.clip.values[i]));
    }
    EXPECT_LT(worst_value, 1e-8);
    double worst_position = 0.0;
    Eigen::Matrix3Xd pa, pb;
    for (int f = 0; f < a->clip.num_frames; ++f) {
      ComputeWorldPositions(a->skeleton, a->clip.frame(f), a->X_WS(), &pa);
      ComputeWorldPositions(b.skeleton, b.clip.frame(f), b.X_WS(), &pb);
      worst_position = std::max(worst_position, (pa - pb).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst_position, 1e-5);  // 0.01 mm
  }
}

TEST(SharedClipsTest, NormalisedClipsArePhysicallySane) {
  for (const std::string& path : testing::SharedClipPaths()) {
    SCOPED_TRACE(path);
    Expected<Motion> m = ReadMotion(path);
    ASSERT_TRUE(m.ok()) << m.error();
    EXPECT_EQ(m->source.unit, LengthUnit::kCentimetre);
    EXPECT_EQ(m->source.up, UpAxis::kY);
    const BodyMeasures body = MeasureBody({m->skeleton, m->clip}, m->X_WS());
    EXPECT_GE(body.standing_height, 1.4);
    EXPECT_LE(body.standing_height, 2.0);
    ASSERT_EQ(body.feet.size(), 2u);
    // The floor is at world z = 0: the lowest foot joint (the toe, which in these rigs pivots
    // 4-5 cm above the sole) sits just above it, never below.
    EXPECT_GT(body.floor_height, 0.0);
    EXPECT_LT(body.floor_height, 0.08);
    // In most frames a foot is within 5 cm of that floor: the clip's vertical placement holds.
    int grounded = 0;
    Eigen::Matrix3Xd p;
    for (int f = 0; f < m->clip.num_frames; ++f) {
      ComputeWorldPositions(m->skeleton, m->clip.frame(f), m->X_WS(), &p);
      const double lowest = std::min(p(2, body.feet[0]), p(2, body.feet[1]));
      if (lowest - body.floor_height < 0.05) ++grounded;
    }
    EXPECT_GT(grounded, 0.9 * m->clip.num_frames);
  }
}

// Held in place (the root's horizontal travel removed, as game engines expect), written and read
// back as a new file, every clip is still read as cm and Y up with its walking joint as the
// body root: a root standing 4 m from the origin still bounces (the shared rigs hang Hips under
// a static joint_Root, which must not be taken for the body).
TEST(SharedClipsTest, InPlaceVersionsAreReadWithTheSameConventionsAndBody) {
  for (const std::string& path : testing::SharedClipPaths()) {
    SCOPED_TRACE(path);
    Expected<Motion> m = ReadMotion(path);
    ASSERT_TRUE(m.ok()) << m.error();
    Expected<BvhDocument> doc = ParseBvh(FormatBvh(Denormalize(testing::InPlace(*m))), "in place");
    ASSERT_TRUE(doc.ok()) << doc.error();
    const Motion still = Normalize(std::move(doc).value());
    EXPECT_EQ(still.source.unit, LengthUnit::kCentimetre);
    EXPECT_EQ(still.source.up, UpAxis::kY);
    EXPECT_EQ(MeasureBody({still.skeleton, still.clip}, still.X_WS()).body_root,
              MeasureBody({m->skeleton, m->clip}, m->X_WS()).body_root);
  }
}

}  // namespace
}  // namespace gaitspace::motion
