// sweep_metadata.h: the metadata line reads back to the same fields, the threshold table
// survives its one-token form exactly, differences are found by field, and bad lines are
// refused.
#include "experiments/sweep_metadata.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gaitspace::experiments {
namespace {

using ::testing::HasSubstr;

TEST(SweepMetadataTest, BadLinesAndFieldsAreRefused) {
  EXPECT_FALSE(ParseMetadataLine("id,key").ok());
  Expected<SweepMetadata> m = ParseMetadataLine("# gaitspace-sweep cycles");
  ASSERT_FALSE(m.ok());
  EXPECT_THAT(m.error(), HasSubstr("'cycles' is not name=value")) << m.error();
  EXPECT_FALSE(ParseThresholdField("no_such_metric:~:1").ok());
  EXPECT_FALSE(ParseThresholdField("float_m:~").ok());
  EXPECT_FALSE(ParseThresholdField("float_m:x:1").ok());
}

TEST(SweepMetadataTest, TheLineReadsBackToTheSameFields) {
  physics::ThresholdTable t = physics::DefaultThresholds();
  t.Find("float_m")->min = -1.0 / 3.0;
  const SweepMetadata m = MakeSweepMetadata(7, "set bytes", t, 1, 3);
  Expected<SweepMetadata> back = ParseMetadataLine(m.Line());
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->fields, m.fields);
  EXPECT_EQ(*back->Get("cycles"), "7");
  EXPECT_EQ(*back->Get("shard"), "1/3");
  Expected<physics::ThresholdTable> table = MetadataThresholds(*back);
  ASSERT_TRUE(table.ok()) << table.error();
  EXPECT_EQ(FormatThresholds(*table), FormatThresholds(t));
  EXPECT_EQ(MakeSweepMetadata(7, "set bytes", t).Get("shard"), nullptr);  // unsharded: no field
}

TEST(SweepMetadataTest, DifferencesAreNamedByField) {
  const physics::ThresholdTable t = physics::DefaultThresholds();
  const SweepMetadata a = MakeSweepMetadata(10, "set", t);
  EXPECT_FALSE(FirstMetadataDifference(a, MakeSweepMetadata(10, "set", t)));
  EXPECT_EQ(FirstMetadataDifference(a, MakeSweepMetadata(2, "set", t)), "cycles");
  EXPECT_EQ(FirstMetadataDifference(a, MakeSweepMetadata(10, "other set", t)), "set");
  physics::ThresholdTable off = t;
  off.Find("id_loaded_slide_m_per_m")->max.reset();
  EXPECT_EQ(FirstMetadataDifference(a, MakeSweepMetadata(10, "set", off)), "thresholds");
  EXPECT_EQ(FirstMetadataDifference(a, MakeSweepMetadata(10, "set", t, 0, 2)), "shard");
  EXPECT_FALSE(FirstMetadataDifference(a, MakeSweepMetadata(10, "set", t, 0, 2), "shard"));
  const std::string msg = MetadataMismatch("x.csv", a, MakeSweepMetadata(2, "set", t), "cycles", ".");
  EXPECT_EQ(msg, "x.csv: --cycles differs from the run that wrote it (file 10, this run 2).");
}

TEST(SweepMetadataTest, FingerprintIsFnv1a64) {
  // Test vectors of FNV-1a 64 (Fowler, Noll, Vo): "" and "a".
  EXPECT_EQ(Fingerprint(""), "fnv1a64:cbf29ce484222325");
  EXPECT_EQ(Fingerprint("a"), "fnv1a64:af63dc4c8601ec8c");
}

}  // namespace
}  // namespace gaitspace::experiments
