// results_csv.h: the header, rows that read back to the same bytes, a torn last line dropped
// (as kill -9 mid-write leaves it) and cut off before appending, errors naming file and line.
#include "experiments/results_csv.h"

#include <cmath>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gaitspace/physics/metrics.h"
#include "temp_files.h"

namespace gaitspace::experiments {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::vector<std::string> kNames = {"normal", "tired"};

PointResult Row(int id, double t) {
  PointResult r;
  r.id = id;
  r.weights = {1 - t, t};
  r.key = "normal=" + std::to_string(1 - t) + ",tired=" + std::to_string(t);
  r.metrics.resize(physics::AllMetrics().size());
  r.metrics[0] = 0.1 * id + 1e-17;
  r.metrics[1] = -1.0 / 3.0;
  r.metrics[2] = std::nan("");
  r.metrics[3] = 1e300 * t;
  r.verdict = id % 2 ? PointVerdict::kImplausible : PointVerdict::kPlausible;
  if (id % 2) r.reasons = {"id_residual_mean_bw 0.6554 > max 0.1", "a \"quoted\", comma reason"};
  return r;
}

TEST(ResultsCsvTest, HeaderNamesWeightsEveryMetricVerdictAndReasons) {
  const std::string h = ResultsCsvHeader(kNames);
  EXPECT_EQ(h.rfind("id,key,w_normal,w_tired,penetration_m,", 0), 0u) << h;
  EXPECT_THAT(h, HasSubstr(",id_residual_p95_bw,"));
  EXPECT_EQ(h.substr(h.size() - 16), ",verdict,reasons");
  size_t commas = 0;
  for (char c : h) commas += c == ',';
  EXPECT_EQ(commas + 1, 2 + kNames.size() + physics::AllMetrics().size() + 2);
}

TEST(ResultsCsvTest, RowsReadBackToTheSameBytes) {
  for (int id = 0; id < 4; ++id) {
    const PointResult r = Row(id, 0.3 * id);
    const std::string line = FormatResultRow(r);
    EXPECT_THAT(line, Not(HasSubstr("\n")));
    Expected<PointResult> back = ParseResultRow(line, kNames.size());
    ASSERT_TRUE(back.ok()) << back.error() << "\n" << line;
    EXPECT_EQ(FormatResultRow(*back), line);
    EXPECT_EQ(back->id, id);
    EXPECT_EQ(back->key, r.key);
    EXPECT_EQ(back->weights, r.weights);
    EXPECT_EQ(back->reasons, r.reasons);
    EXPECT_EQ(*back->metrics[1], -1.0 / 3.0);  // exact
    EXPECT_TRUE(std::isnan(*back->metrics[2]));
    EXPECT_FALSE(back->metrics[5].has_value());  // not measured stays empty
  }
  EXPECT_FALSE(ParseResultRow("1,2,3", kNames.size()).ok());
  std::string bad_id = FormatResultRow(Row(0, 0));
  bad_id.insert(0, 1, 'x');
  EXPECT_FALSE(ParseResultRow(bad_id, kNames.size()).ok());
  // The verdict column holds one of the four names (PointVerdict), nothing else.
  std::string row = FormatResultRow(Row(0, 0));
  const size_t at = row.find(",plausible,");
  ASSERT_NE(at, std::string::npos) << row;
  row.replace(at + 1, 9, "plausibl");
  const Expected<PointResult> unknown = ParseResultRow(row, kNames.size());
  ASSERT_FALSE(unknown.ok());
  EXPECT_THAT(unknown.error(), HasSubstr("verdict 'plausibl'")) << unknown.error();
}

TEST(ResultsCsvTest, ATornLastLineIsDroppedAndCutBeforeAppending) {
  const std::string whole = testing::FreshPath("whole.csv"), torn = testing::FreshPath("torn.csv");
  {
    Expected<ResultsCsvWriter> w = ResultsCsvWriter::Create(whole, kNames);
    ASSERT_TRUE(w.ok()) << w.error();
    for (int id = 0; id < 5; ++id) ASSERT_TRUE(w->Write(Row(id, 0.25 * id)).ok());
  }
  {
    Expected<ResultsCsvWriter> w = ResultsCsvWriter::Create(torn, kNames);
    ASSERT_TRUE(w.ok()) << w.error();
    for (int id = 0; id < 3; ++id) ASSERT_TRUE(w->Write(Row(id, 0.25 * id)).ok());
  }
  const std::string row3 = FormatResultRow(Row(3, 0.75));
  {
    std::ofstream out(torn, std::ios::app | std::ios::binary);
    out << row3.substr(0, row3.size() / 2);  // killed mid-write
  }
  Expected<ResultsCsvContents> c = ReadResultsCsv(torn, kNames);
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_EQ(c->rows.size(), 3u);
  EXPECT_TRUE(c->dropped_partial_line);
  EXPECT_EQ(c->rows[2].id, 2);
  {
    Expected<ResultsCsvWriter> w = ResultsCsvWriter::Continue(torn, c->valid_bytes);
    ASSERT_TRUE(w.ok()) << w.error();
    for (int id = 3; id < 5; ++id) ASSERT_TRUE(w->Write(Row(id, 0.25 * id)).ok());
  }
  EXPECT_EQ(testing::FileBytes(torn), testing::FileBytes(whole));
  c = ReadResultsCsv(whole, kNames);
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_EQ(c->rows.size(), 5u);
  EXPECT_FALSE(c->dropped_partial_line);
}

TEST(ResultsCsvTest, ErrorsNameTheFileAndLine) {
  const std::string p = testing::FreshPath("errors.csv");
  EXPECT_FALSE(ReadResultsCsv(p, kNames).ok());  // missing
  {
    Expected<ResultsCsvWriter> w = ResultsCsvWriter::Create(p, kNames);
    ASSERT_TRUE(w.ok()) << w.error();
    ASSERT_TRUE(w->Write(Row(0, 0)).ok());
  }
  EXPECT_FALSE(ResultsCsvWriter::Create(p, kNames).ok());  // never overwrites
  Expected<ResultsCsvContents> c = ReadResultsCsv(p, std::vector<std::string>{"normal", "proud"});
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.error(), HasSubstr(p + ":1: the header")) << c.error();
  {
    std::ofstream out(p, std::ios::app | std::ios::binary);
    out << "1,garbage\n";
  }
  c = ReadResultsCsv(p, kNames);
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.error(), HasSubstr(p + ":3: expected")) << c.error();
}

// The text parser reads what the file reader reads, and its errors name the given source.
TEST(ResultsCsvTest, ParsedTextEqualsTheFileRead) {
  const std::string p = testing::FreshPath("parsed.csv");
  {
    Expected<ResultsCsvWriter> w = ResultsCsvWriter::Create(p, kNames);
    ASSERT_TRUE(w.ok()) << w.error();
    for (int id = 0; id < 3; ++id) ASSERT_TRUE(w->Write(Row(id, 0.25 * id)).ok());
  }
  Expected<ResultsCsvContents> file = ReadResultsCsv(p);
  Expected<ResultsCsvContents> text = ParseResultsCsv(testing::FileBytes(p), "in memory");
  ASSERT_TRUE(file.ok()) << file.error();
  ASSERT_TRUE(text.ok()) << text.error();
  EXPECT_EQ(text->gait_names, file->gait_names);
  ASSERT_EQ(text->rows.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(FormatResultRow(text->rows[i]), FormatResultRow(file->rows[i]));
  EXPECT_EQ(text->valid_bytes, file->valid_bytes);
  Expected<ResultsCsvContents> bad = ParseResultsCsv(testing::FileBytes(p) + "1,garbage\n", "in memory");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().rfind("in memory:5: ", 0), 0u) << bad.error();
  // An id beyond int (found by fuzzing: its conversion was undefined) is an error.
  std::string huge = FormatResultRow(Row(3, 0.75));
  huge.replace(0, 1, "2.2e85");
  bad = ParseResultsCsv(testing::FileBytes(p) + huge + "\n", "in memory");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.error(), HasSubstr("in memory:5: id '2.2e85' is not a whole number")) << bad.error();
}

// A file saved with CRLF line ends (a spreadsheet on Windows) reads as the LF file does, and a
// carriage return inside a field reads as the space it is written as (found by fuzzing: a
// reason ending in ";\r" was written as "; " and then read back as a different reason).
TEST(ResultsCsvTest, CarriageReturnsReadAsTheyAreWritten) {
  const std::string p = testing::FreshPath("crlf.csv");
  {
    Expected<ResultsCsvWriter> w = ResultsCsvWriter::Create(p, kNames);
    ASSERT_TRUE(w.ok()) << w.error();
    for (int id = 0; id < 3; ++id) ASSERT_TRUE(w->Write(Row(id, 0.25 * id)).ok());
  }
  const std::string lf = testing::FileBytes(p);
  std::string crlf;
  for (char c : lf) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  Expected<ResultsCsvContents> a = ParseResultsCsv(lf, "lf");
  Expected<ResultsCsvContents> b = ParseResultsCsv(crlf, "crlf");
  ASSERT_TRUE(a.ok()) << a.error();
  ASSERT_TRUE(b.ok()) << b.error();
  ASSERT_EQ(b->rows.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(FormatResultRow(b->rows[i]), FormatResultRow(a->rows[i]));

  PointResult r = Row(1, 0.5);
  r.reasons = {"first", "ends;"};
  std::string line = FormatResultRow(r) + "\r";
  line.insert(line.size() - 1, "\r");  // "...ends;\r\r": one in the field, one CRLF
  Expected<PointResult> once = ParseResultRow(line, kNames.size());
  ASSERT_TRUE(once.ok()) << once.error();
  EXPECT_EQ(once->reasons, (std::vector<std::string>{"first", "ends"}));
  Expected<PointResult> twice = ParseResultRow(FormatResultRow(*once), kNames.size());
  ASSERT_TRUE(twice.ok()) << twice.error();
  EXPECT_EQ(FormatResultRow(*twice), FormatResultRow(*once));
}

}  // namespace
}  // namespace gaitspace::experiments
