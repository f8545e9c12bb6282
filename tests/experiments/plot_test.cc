// plot_canvas.h, plot_charts.h, plot_results.h: SVG and PNG of the same primitives, the limit
// and boundary placement, and which chart a sweep's rows give (1-D vs 2-D detection, errors).
#include "point_rows.h"
#include "experiments/plot_results.h"

#include <lodepng.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/plot_charts.h"
#include "experiments/weight_sampler.h"
#include "gaitspace/physics/metrics.h"
#include "temp_files.h"

namespace gaitspace::experiments {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kNames = {"a", "b", "c"};
constexpr const char* kMetric = "id_loaded_slide_m_per_m";  // a judged metric (default max 0.3)

PointResult Row(int id, std::vector<double> w, bool plausible) {
  PointResult r = gaitspace::testing::PointRow(kNames, id, w, plausible);
  r.reasons.clear();
  gaitspace::testing::SetMetric(&r, kMetric, 0.1 + w[1]);
  return r;
}

PlotRequest Req(std::string metric, std::string line = "", std::string grid = "") {
  PlotRequest r;
  r.metric = std::move(metric);
  for (const auto& [kind, text] : {std::pair{"line", line}, std::pair{"grid", grid}}) {
    if (text.empty()) continue;
    Expected<WeightShape> s = WeightShape::Parse(*FindWeightShape(kind), text);
    EXPECT_TRUE(s.ok()) << s.error();
    if (s.ok()) r.shape = *s;
  }
  r.source = "x.csv";
  return r;
}

ResultsCsvContents Csv(std::vector<PointResult> rows) { return gaitspace::testing::RowsCsv(kNames, std::move(rows)); }

TEST(PlotTest, BadRequestsAreRefused) {
  const ResultsCsvContents line = Csv({Row(0, {1, 0, 0}, true), Row(1, {0.5, 0.5, 0}, false)});
  EXPECT_FALSE(PlotResults(line, Req("no_metric")).ok());
  Expected<PlotOutcome> unknown = PlotResults(line, Req(kMetric, "a:zz"));
  ASSERT_FALSE(unknown.ok());
  EXPECT_THAT(unknown.error(), HasSubstr("x.csv: --line: unknown gait 'zz'")) << unknown.error();
  EXPECT_FALSE(PlotResults(Csv({}), Req(kMetric)).ok());
  const ResultsCsvContents halton = Csv({Row(0, {0.1, 0.2, 0.3}, true), Row(1, {0.4, 0.5, 0.6}, true)});
  Expected<PlotOutcome> three = PlotResults(halton, Req(kMetric));
  ASSERT_FALSE(three.ok());
  EXPECT_THAT(three.error(), HasSubstr("3 weight columns vary")) << three.error();
  EXPECT_FALSE(PlotResults(halton, Req(kMetric, "", "a,b")).ok());  // no row has c = 0
  EXPECT_FALSE(PlotCanvas(10, 10).Write(testing::FreshPath("plot.jpg")).ok());
}

TEST(PlotTest, OneOrTwoVaryingWeightsGiveACurveOrAHeatMap) {
  std::vector<PointResult> line, grid;
  for (int i = 0; i <= 4; ++i) line.push_back(Row(i, {1 - 0.25 * i, 0.25 * i, 0}, i < 3));
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) grid.push_back(Row(3 * i + j, {0.5 * i, 0.5 * j, 0}, i + j < 3));
  }
  Expected<PlotOutcome> curve = PlotResults(Csv(line), Req(kMetric));
  ASSERT_TRUE(curve.ok()) << curve.error();
  EXPECT_EQ(curve->description, "curve along w_b, 5 points");
  const std::string svg = curve->canvas.ToSvg();
  EXPECT_THAT(svg, HasSubstr("id_loaded_slide_m_per_m (m/m)"));  // the metric's unit
  EXPECT_THAT(svg, HasSubstr("max 0.3"));                        // the default threshold
  EXPECT_THAT(svg, HasSubstr("limit ~0.625"));         // between t = 0.5 and 0.75
  Expected<PlotOutcome> chosen = PlotResults(Csv(line), Req(kMetric, "a:b"));
  ASSERT_TRUE(chosen.ok()) << chosen.error();
  EXPECT_EQ(chosen->description, "curve along line a:b, 5 points");
  Expected<PlotOutcome> map = PlotResults(Csv(grid), Req(kMetric));
  ASSERT_TRUE(map.ok()) << map.error();
  EXPECT_EQ(map->description, "heat map over grid a,b, 9 points");
  EXPECT_THAT(map->canvas.ToSvg(), HasSubstr("6 of 9 plausible"));
}

TEST(PlotTest, PlausibilityChangesSitBetweenNeighbours) {
  EXPECT_EQ(PlausibilityChanges({-1, 0, 1, 2}, {false, true, true, false}), (std::vector<double>{-0.5, 1.5}));
  EXPECT_TRUE(PlausibilityChanges({0, 1}, {true, true}).empty());
}

TEST(PlotTest, PngAndSvgAreWrittenAndDeterministic) {
  PlotCanvas c(40, 30);
  c.Rect(0, 0, 20, 30, {255, 0, 0});
  c.Line(0, 29, 39, 29, 2, {0, 0, 255});
  c.Text(2, 20, "A1", 10);
  const std::string png = testing::FreshPath("c.png"), svg = testing::FreshPath("c.svg");
  ASSERT_TRUE(c.Write(png).ok());
  ASSERT_TRUE(c.Write(svg).ok());
  std::vector<unsigned char> pixels;
  unsigned w = 0, h = 0;
  ASSERT_EQ(lodepng::decode(pixels, w, h, png, LCT_RGB, 8), 0u);
  EXPECT_EQ(w, 40u);
  EXPECT_EQ(h, 30u);
  EXPECT_EQ(pixels[(5 * 40 + 30) * 3], 255);  // white where nothing was drawn
  EXPECT_EQ(pixels[(5 * 40 + 19) * 3 + 1], 0);  // red rectangle: no green
  EXPECT_EQ(pixels[(29 * 40 + 30) * 3 + 2], 255);  // blue line
  EXPECT_EQ(pixels[(29 * 40 + 30) * 3], 0);
  EXPECT_EQ(c.Rasterize(), c.Rasterize());
  EXPECT_EQ(testing::FileBytes(svg).rfind("<svg xmlns=", 0), 0u);
  EXPECT_THAT(testing::FileBytes(svg), HasSubstr(">A1</text>"));
}

}  // namespace
}  // namespace gaitspace::experiments
