#include "gaitspace/render/support_polygon.h"

#include <gtest/gtest.h>

#include "gaitspace/render/render_job.h"

namespace gaitspace::render {
namespace {

TEST(ConvexHull, DropsInteriorAndCollinearPointsCounterClockwise) {
  const std::vector<Eigen::Vector2d> hull = ConvexHull(
      {{0, 0}, {1, 0}, {0.5, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.2, 0.7}, {1, 1}});
  ASSERT_EQ(hull.size(), 4u);
  double area2 = 0;  // shoelace: positive for counter-clockwise
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_DOUBLE_EQ(area2, 2.0);
}

TEST(ConvexHull, DegenerateSetsKeepTheirPoints) {
  EXPECT_TRUE(ConvexHull({}).empty());
  EXPECT_EQ(ConvexHull({{1, 2}, {1, 2}}).size(), 1u);
  EXPECT_EQ(ConvexHull({{0, 0}, {1, 1}}).size(), 2u);
  EXPECT_EQ(ConvexHull({{0, 0}, {1, 1}, {2, 2}}).size(), 2u);  // collinear: the segment's ends
}

TEST(RenderOptions, InvalidInputsFirst) {
  std::string why;
  RenderOptions o;
  EXPECT_FALSE(o.IsValid(&why));  // no input
  o.input = "walks.json";
  EXPECT_FALSE(o.IsValid(&why));  // no output
  o.output = "walk.avi";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("walk.avi"), std::string::npos);
  o.output = "frame_%d_%d.png";
  EXPECT_FALSE(o.IsValid(&why));
  o.output = "walk.png";
  EXPECT_TRUE(o.IsValid(&why)) << why;
  for (double s : {0.0, -1.0, 601.0}) {
    RenderOptions bad = o;
    bad.seconds = s;
    EXPECT_FALSE(bad.IsValid(&why)) << s;
  }
  RenderOptions bad = o;
  bad.width = 8;
  EXPECT_FALSE(bad.IsValid(&why));
  bad = o;
  bad.fps = 0;
  EXPECT_FALSE(bad.IsValid(&why));
}

TEST(ClassifyOutput, ByExtensionAndCounter) {
  EXPECT_EQ(ClassifyOutput("a/b.png"), OutputKind::kPng);
  EXPECT_EQ(ClassifyOutput("a/f_%04d.png"), OutputKind::kPngSequence);
  EXPECT_EQ(ClassifyOutput("a/f_%d.png"), OutputKind::kPngSequence);
  EXPECT_EQ(ClassifyOutput("a%d/f.png"), std::nullopt);  // the counter belongs in the file name
  EXPECT_EQ(ClassifyOutput("f_%s.png"), std::nullopt);
  EXPECT_EQ(ClassifyOutput("walk.mp4"), OutputKind::kVideo);
  EXPECT_EQ(ClassifyOutput("walk.txt"), std::nullopt);
  EXPECT_EQ(ParseRenderMode("both"), RenderMode::kBoth);
  EXPECT_EQ(ParseRenderMode("ragdoll"), std::nullopt);
}

}  // namespace
}  // namespace gaitspace::render
