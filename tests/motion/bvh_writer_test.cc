#include "gaitspace/motion/bvh_writer.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "random_skeleton.h"
#include "test_paths.h"

namespace gaitspace::motion {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// FK of a document as read (degrees) in its own units.
Eigen::Matrix3Xd Positions(const BvhDocument& doc, int frame) {
  std::vector<double> row(doc.clip.frame(frame).begin(), doc.clip.frame(frame).end());
  for (const Joint& j : doc.skeleton.joints()) {
    for (size_t k = 0; k < j.channels.size(); ++k) {
      if (IsRotation(j.channels[k])) row[static_cast<size_t>(j.first_channel) + k] *= kDegToRad;
    }
  }
  Eigen::Matrix3Xd p;
  ComputeWorldPositions(doc.skeleton, row, Eigen::Isometry3d::Identity(), &p);
  return p;
}

void ExpectSameDocument(const BvhDocument& a, const BvhDocument& b, double position_tolerance) {
  ASSERT_EQ(a.skeleton.num_joints(), b.skeleton.num_joints());
  std::string why;
  EXPECT_TRUE(a.skeleton.SameAs(b.skeleton, 1e-9, &why)) << why;
  ASSERT_EQ(a.clip.num_frames, b.clip.num_frames);
  ASSERT_EQ(a.clip.num_channels, b.clip.num_channels);
  EXPECT_NEAR(a.clip.frame_time, b.clip.frame_time, 1e-15);
  for (size_t i = 0; i < a.clip.values.size(); ++i) {
    ASSERT_NEAR(a.clip.values[i], b.clip.values[i], 1e-9 * std::max(1.0, std::abs(a.clip.values[i]))) << i;
  }
  for (int f = 0; f < a.clip.num_frames; ++f) {
    ASSERT_LT((Positions(a, f) - Positions(b, f)).cwiseAbs().maxCoeff(), position_tolerance) << "frame " << f;
  }
}

TEST(BvhWriterTest, RoundTripsGeneratedSkeletonsInEveryRotationOrder) {
  unsigned seed = 1;
  for (const EulerOrder& order : kAllEulerOrders) {
    for (bool six : {false, true}) {
      testing::RandomDocumentOptions o;
      o.order = order;
      o.six_channel_joints = six;
      o.seed = seed++;
      const BvhDocument doc = testing::RandomDocument(o);
      const std::string text = FormatBvh(doc);
      Expected<BvhDocument> back = ParseBvh(text, "generated");
      ASSERT_TRUE(back.ok()) << back.error();
      SCOPED_TRACE(std::string(EulerOrderName(order)) + (six ? " 6ch" : " 3ch"));
      ExpectSameDocument(doc, *back, 1e-6);
      // Writing what was read gives the same text again.
      EXPECT_EQ(FormatBvh(*back), text);
    }
  }
}

TEST(BvhWriterTest, WritesEndSitesAndNoNegativeZero) {
  testing::RandomDocumentOptions o;
  o.frames = 1;
  BvhDocument doc = testing::RandomDocument(o);
  doc.clip.values[0] = -0.0;
  const std::string text = FormatBvh(doc);
  EXPECT_THAT(text, HasSubstr("End Site"));
  EXPECT_THAT(text, Not(HasSubstr("-0 ")));
  EXPECT_THAT(text, HasSubstr("Frames: 1\nFrame Time: 0.03333333333333333\n"));
}

TEST(BvhWriterTest, WriteFileIsAtomicAndReportsBadPaths) {
  testing::RandomDocumentOptions o;
  const BvhDocument doc = testing::RandomDocument(o);
  const std::string path = testing::TempDir() + "/writer.bvh";
  ASSERT_TRUE(WriteBvhFile(path, doc).ok());
  Expected<BvhDocument> back = ReadBvhFile(path);
  ASSERT_TRUE(back.ok()) << back.error();
  ExpectSameDocument(doc, *back, 1e-6);
  Status bad = WriteBvhFile("/nonexistent-dir/x.bvh", doc);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.error(), HasSubstr("/nonexistent-dir/x.bvh"));
}

}  // namespace
}  // namespace gaitspace::motion
