// html_report.h: the page's sections and figures, that it is self-contained (no script, no
// address but SVG's namespace), escaping, errors, and which rows get a thumbnail.
#include "point_rows.h"
#include "experiments/html_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/weight_sampler.h"
#include "gaitspace/physics/metrics.h"
#include "sweep_fixtures.h"

namespace gaitspace::experiments {
namespace {

using ::testing::HasSubstr;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

PointResult Row(const std::vector<std::string>& names, int id, std::vector<double> w, bool plausible) {
  PointResult r = gaitspace::testing::PointRow(names, id, w, plausible);
  gaitspace::testing::SetMetric(&r, "skate_m_per_m", 0.1 * (1 + w[1] * w[1]));
  return r;
}

// Rows of a limit search along w_<names[1]> from the average: plausible for |t| <= 1.
ResultsCsvContents Csv(const std::vector<std::string>& names) {
  ResultsCsvContents c;
  c.gait_names = names;
  int id = 0;
  for (double t : {0.0, 0.5, 1.0, 1.5, -0.5, -1.0, -1.5}) c.rows.push_back(Row(names, id++, {0, t}, std::abs(t) <= 1));
  return c;
}

TEST(HtmlReportTest, SectionsFiguresAndLimits) {
  const ResultsCsvContents csv = Csv({"normal", "tired"});
  const gait::GaitSet set = testing::WalkerSet(1);  // tired's fit not recorded: the page says so
  ASSERT_EQ(set.gaits.size(), 2u);
  HtmlReportInput in;
  in.csv_path = "out.csv";
  in.csv = &csv;
  in.set_path = "set.json";
  in.set = &set;
  ReportThumbnail drawn{&csv.rows[0], {'P', 'N', 'G'}, ""};
  ReportThumbnail failed{&csv.rows[3], {}, "no offscreen OpenGL"};
  in.thumbnails = {drawn, failed};
  Expected<std::string> html = HtmlReport(in);
  ASSERT_TRUE(html.ok()) << html.error();
  const std::string& h = *html;
  EXPECT_EQ(h.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* id : {"sweep", "fit", "map", "limits", "blends"}) EXPECT_EQ(Count(h, "id=\"" + std::string(id) + "\""), 1) << id;
  EXPECT_EQ(Count(h, "<svg "), 3);  // two fit bar charts and the curve along w_tired
  EXPECT_EQ(Count(h, "</svg>"), 3);
  EXPECT_THAT(h, HasSubstr("7 points over the weights of normal, tired: 2 <span class=\"implausible\">implausible</span>; "
                   "5 <span class=\"plausible\">plausible</span>;"));
  EXPECT_THAT(h, HasSubstr("not known (the set does not record this gait"));
  // The limit each way: last plausible 1 (-1), first implausible 1.5 (-1.5), with the reason.
  EXPECT_THAT(h, HasSubstr("<td class=\"l\">w_tired</td><td class=\"l\">t &gt; 0</td><td class=\"l\">limit</td><td>1</td><td>1.5</td>"));
  EXPECT_THAT(h, HasSubstr("<td>-1</td><td>-1.5</td><td>3</td><td class=\"l why\">skate_m_per_m 0.5 &gt; max 0.45"));
  EXPECT_THAT(h, HasSubstr("src=\"data:image/png;base64,UE5H\""));  // "PNG"
  EXPECT_THAT(h, HasSubstr("no offscreen OpenGL"));
  EXPECT_THAT(h, HasSubstr("<code>average</code>"));
  EXPECT_THAT(h, HasSubstr("<code>tired=1.5</code>"));
  // Self-contained: no script, no address but the SVG namespace.
  EXPECT_EQ(Count(h, "<script"), 0);
  EXPECT_EQ(Count(h, "http"), Count(h, "http://www.w3.org/2000/svg"));
  // The same inputs give the same page.
  EXPECT_EQ(*HtmlReport(in), h);
}

TEST(HtmlReportTest, WithoutSetEscapesAndErrors) {
  const ResultsCsvContents csv = Csv({"a&b", "<c>"});
  HtmlReportInput in;
  in.csv_path = "x<y>.csv";
  in.csv = &csv;
  in.thumbnails_note = "No thumbnails: they need the gait set.";
  Expected<std::string> html = HtmlReport(in);
  ASSERT_TRUE(html.ok()) << html.error();
  EXPECT_EQ(html->find("<c>"), std::string::npos);
  EXPECT_NE(html->find("a&amp;b, &lt;c&gt;"), std::string::npos);
  EXPECT_NE(html->find("x&lt;y&gt;.csv"), std::string::npos);
  EXPECT_NE(html->find("No gait set given"), std::string::npos);
  EXPECT_NE(html->find("No thumbnails: they need the gait set."), std::string::npos);
  EXPECT_EQ(Count(*html, "<svg "), 1);

  in.metric = "no_such_metric";
  EXPECT_FALSE(HtmlReport(in).ok());
  in.metric = "id_residual_mean_bw";  // forced: every figure shows it
  Expected<std::string> forced = HtmlReport(in);
  ASSERT_TRUE(forced.ok());
  EXPECT_NE(forced->find("id_residual_mean_bw along"), std::string::npos);
  in.metric.clear();
  in.csv = nullptr;
  EXPECT_FALSE(HtmlReport(in).ok());
}

TEST(HtmlReportTest, ScatteredSamplesHaveNoMap) {
  ResultsCsvContents csv;
  csv.gait_names = {"a", "b"};
  csv.rows = {Row(csv.gait_names, 0, {0.3, 0.7}, true), Row(csv.gait_names, 1, {0.9, 0.2}, false)};
  HtmlReportInput in;
  in.csv_path = "s.csv";
  in.csv = &csv;
  Expected<std::string> html = HtmlReport(in);
  ASSERT_TRUE(html.ok()) << html.error();
  EXPECT_NE(html->find("lie on no line or grid"), std::string::npos);
  EXPECT_EQ(Count(*html, "<svg "), 0);
}

TEST(HtmlReportTest, SelectedBlends) {
  const ResultsCsvContents csv = Csv({"normal", "tired"});
  // The average, then the limits' ends (up: t = 1, 1.5; down: -1, -1.5), then the farthest
  // plausible / nearest implausible not yet taken (0.5 and -0.5 are nearer than the limits).
  std::vector<int> ids;
  for (const PointResult* r : SelectReportBlends(csv, 10)) ids.push_back(r->id);
  EXPECT_EQ(ids, (std::vector<int>{0, 2, 3, 5, 6, 1, 4}));
  ids.clear();
  for (const PointResult* r : SelectReportBlends(csv, 3)) ids.push_back(r->id);
  EXPECT_EQ(ids, (std::vector<int>{0, 2, 3}));
  EXPECT_TRUE(SelectReportBlends(csv, 0).empty());
}

}  // namespace
}  // namespace gaitspace::experiments
