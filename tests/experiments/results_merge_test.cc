// results_merge.h: the shards of a sweep merge into the unsharded file byte for byte; shards of
// another sweep, duplicate ids and missing shards are refused.
#include "experiments/results_merge.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "experiments/sweep.h"
#include "sweep_fixtures.h"
#include "temp_files.h"

namespace gaitspace::experiments {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kNames = {"a", "b"};

std::vector<std::vector<double>> Grid() {
  std::vector<std::vector<double>> w;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) w.push_back({0.25 * i, 0.25 * j});
  }
  return w;
}

// Runs the 16-point sweep as shard i/n (n = 1: unsharded) into `name`; returns its path.
std::string RunShard(const std::string& name, int i, int n, int cycles = 10) {
  SweepOptions o;
  o.csv_path = testing::FreshPath(name);
  o.jobs = 2;
  o.shard_index = i;
  o.shard_count = n;
  o.metadata = MakeSweepMetadata(cycles, "set", physics::DefaultThresholds(), i, n);
  Expected<Sweep> s = Sweep::Open(kNames, testing::FakeEvaluate, o);
  EXPECT_TRUE(s.ok()) << s.error();
  if (s.ok()) {
    EXPECT_TRUE(s->Run(Grid()).ok());
  }
  return o.csv_path;
}

TEST(ResultsMergeTest, ShardsMergeIntoTheUnshardedFileByteForByte) {
  const std::string whole = RunShard("whole.csv", 0, 1);
  const std::vector<std::string> shards = {RunShard("s2.csv", 2, 3), RunShard("s0.csv", 0, 3), RunShard("s1.csv", 1, 3)};
  Expected<ResultsCsvContents> merged = MergeResults(shards);
  ASSERT_TRUE(merged.ok()) << merged.error();
  const std::string out = testing::FreshPath("merged.csv");
  ASSERT_TRUE(WriteResults(out, *merged).ok());
  EXPECT_EQ(testing::FileBytes(out), testing::FileBytes(whole));
  EXPECT_FALSE(WriteResults(out, *merged).ok());  // never overwrites
}

TEST(ResultsMergeTest, MismatchedDuplicateAndMissingShardsAreRefused) {
  const std::string s0 = RunShard("m0.csv", 0, 2), s1 = RunShard("m1.csv", 1, 2);
  const std::string other = RunShard("m1_cycles2.csv", 1, 2, 2);
  Expected<ResultsCsvContents> cycles = MergeResults({s0, other});
  ASSERT_FALSE(cycles.ok());
  EXPECT_THAT(cycles.error(), HasSubstr("--cycles differs")) << cycles.error();
  Expected<ResultsCsvContents> dup = MergeResults({s0, s1, s0});
  ASSERT_FALSE(dup.ok());
  EXPECT_THAT(dup.error(), HasSubstr("id 0 is also in")) << dup.error();
  Expected<ResultsCsvContents> missing = MergeResults({s1});
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.error(), HasSubstr("id 0 is in none")) << missing.error();
  EXPECT_FALSE(MergeResults({}).ok());
  // Another gait set: the header differs.
  SweepOptions o;
  o.csv_path = testing::FreshPath("names.csv");
  o.metadata = MakeSweepMetadata(10, "set", physics::DefaultThresholds(), 1, 2);
  {
    Expected<Sweep> s = Sweep::Open({"a", "c"}, testing::FakeEvaluate, o);
    ASSERT_TRUE(s.ok());
  }
  Expected<ResultsCsvContents> header = MergeResults({s0, o.csv_path});
  ASSERT_FALSE(header.ok());
  EXPECT_THAT(header.error(), HasSubstr("header differs")) << header.error();
}

}  // namespace
}  // namespace gaitspace::experiments
