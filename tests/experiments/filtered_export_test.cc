// filtered_export.h: the margin of a row, and the export of a sweep's plausible rows as BVH, a
// gait set and selection.json recording the weights and metrics each was chosen on; a set that
// is not the sweep's is refused.
#include "point_rows.h"
#include "experiments/filtered_export.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/weight_sampler.h"
#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_sampling.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/physics/metrics.h"
#include "sweep_fixtures.h"
#include "temp_files.h"
#include "test_paths.h"

namespace gaitspace::experiments {
namespace {

using ::testing::HasSubstr;

PointResult Row(int id, std::vector<double> w, double slide, const std::string& verdict) {
  PointResult r = gaitspace::testing::PointRow({"normal", "tired"}, id, std::move(w), *ParsePointVerdict(verdict));
  gaitspace::testing::SetMetric(&r, "id_loaded_slide_m_per_m", slide);
  gaitspace::testing::SetMetric(&r, "penetration_m", 0.01);
  return r;
}

TEST(FilteredExportTest, InvalidOptionsAreRefused) {
  std::string e;
  EXPECT_FALSE(ExportOptions{}.IsValid(&e));
  ExportOptions o;
  o.out_dir = "x";
  o.cycles = 0;
  EXPECT_FALSE(o.IsValid(&e));
  o.cycles = 2;
  o.min_margin = std::nan("");
  EXPECT_FALSE(o.IsValid(&e));
}

TEST(FilteredExportTest, MarginIsTheLeastRelativeRoomToAnyBound) {
  const physics::ThresholdTable t = physics::DefaultThresholds();
  // loaded slide 0.24 of max 0.3: 0.2; penetration 0.01 of max 0.05: 0.8 -> 0.2.
  EXPECT_NEAR(*PlausibleMargin(Row(0, {1, 0}, 0.24, "plausible"), t), 0.2, 1e-12);
  EXPECT_LT(*PlausibleMargin(Row(0, {1, 0}, 0.9, "implausible"), t), 0);
  PointResult none = Row(0, {1, 0}, 0, "plausible");
  none.metrics.assign(none.metrics.size(), std::nullopt);
  EXPECT_FALSE(PlausibleMargin(none, t));
}

TEST(FilteredExportTest, PlausibleRowsBecomeBvhAndASetWithTheirWeightsAndMetrics) {
  const gait::GaitSet set = testing::WalkerSet();
  const std::string bytes = gait::GaitSetToJson(set);
  ResultsCsvContents csv;
  csv.gait_names = {"normal", "tired"};
  csv.metadata = MakeSweepMetadata(2, bytes, physics::DefaultThresholds());
  csv.rows = {Row(0, {1, 0}, 0.06, "plausible"), Row(1, {0.5, 0.5}, 0.27, "plausible"),
              Row(2, {0, 1}, 0.5, "implausible")};
  ExportOptions o;
  o.csv_path = "sweep.csv";
  o.set_path = "set.json";
  o.out_dir = gaitspace::testing::TempDir() + "/export";
  std::filesystem::remove_all(o.out_dir);
  o.cycles = 2;
  o.min_margin = 0.5;  // row 1's margin is 0.1: left out
  Expected<std::vector<ExportedBlend>> out = ExportPlausible(csv, set, bytes, o);
  ASSERT_TRUE(out.ok()) << out.error();
  ASSERT_EQ(out->size(), 1u);
  EXPECT_EQ((*out)[0].name, "blend_0");
  Expected<motion::Motion> m = motion::ReadMotion(o.out_dir + "/blend_0.bvh");
  ASSERT_TRUE(m.ok()) << m.error();
  Expected<gait::GaitSet> back = gait::ReadGaitSet(o.out_dir + "/set.json");
  ASSERT_TRUE(back.ok()) << back.error();
  ASSERT_EQ(back->gaits.size(), 1u);
  EXPECT_EQ(back->gaits[0].name, "blend_0");
  const nlohmann::json sel = nlohmann::json::parse(testing::FileBytes(o.out_dir + "/selection.json"));
  EXPECT_EQ(sel["exported"], 1);
  EXPECT_EQ(sel["min_margin"], 0.5);
  EXPECT_EQ(sel["blends"][0]["weights"]["normal"], 1.0);
  EXPECT_EQ(sel["blends"][0]["metrics"]["id_loaded_slide_m_per_m"], 0.06);
  EXPECT_EQ(sel["blends"][0]["bvh"], "blend_0.bvh");
  // The file holds the motion the sweep judged: the blend with its feet cleaned.
  EXPECT_EQ(sel["blends"][0]["feet"], "cleaned");
  gait::GaitSamplingOptions so;
  so.cycles = 2;
  so.fps = o.fps;
  Expected<motion::Motion> raw = gait::SampleGait(*gait::BlendGaits(set, std::vector<double>{1, 0}), *set.space, so);
  ASSERT_TRUE(raw.ok()) << raw.error();
  ASSERT_EQ(m->clip.values.size(), raw->clip.values.size());
  EXPECT_NE(m->clip.values, raw->clip.values);
  EXPECT_EQ(sel["sweep_metadata"]["cycles"], "2");
  // Deterministic: the same export gives the same bytes.
  const std::string first = testing::FileBytes(o.out_dir + "/blend_0.bvh");
  ASSERT_TRUE(ExportPlausible(csv, set, bytes, o).ok());
  EXPECT_EQ(testing::FileBytes(o.out_dir + "/blend_0.bvh"), first);
  // Margin 0: both plausible rows.
  o.min_margin = 0;
  Expected<std::vector<ExportedBlend>> both = ExportPlausible(csv, set, bytes, o);
  ASSERT_TRUE(both.ok()) << both.error();
  EXPECT_EQ(both->size(), 2u);
  // A narrower export into the same folder leaves none of the wider one's files behind.
  o.min_margin = 0.5;
  ASSERT_TRUE(ExportPlausible(csv, set, bytes, o).ok());
  EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/blend_0.bvh"));
  EXPECT_FALSE(std::filesystem::exists(o.out_dir + "/blend_1.bvh"));
  o.min_margin = 0;
  // Another set's bytes: refused, naming the set file.
  Expected<std::vector<ExportedBlend>> other = ExportPlausible(csv, set, bytes + " ", o);
  ASSERT_FALSE(other.ok());
  EXPECT_THAT(other.error(), HasSubstr("set.json: not the gait set sweep.csv was swept with")) << other.error();
  csv.gait_names = {"normal", "proud"};
  EXPECT_FALSE(ExportPlausible(csv, set, bytes, o).ok());
}

}  // namespace
}  // namespace gaitspace::experiments
