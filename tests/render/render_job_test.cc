// render_job.h: invalid options are refused before anything is drawn; outputs are classified
// by their extension and frame counter.
#include "gaitspace/render/render_job.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gaitspace::render {
namespace {

using ::testing::HasSubstr;

TEST(RenderOptions, InvalidInputsFirst) {
  std::string why;
  RenderOptions o;
  EXPECT_FALSE(o.IsValid(&why));  // no input
  o.input = "walks.json";
  EXPECT_FALSE(o.IsValid(&why));  // no output
  o.output = "walk.avi";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("walk.avi"));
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
