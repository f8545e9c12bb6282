// sweep.h: the results CSV is the same bytes for any number of jobs (a fake evaluator with
// jittered timing, then real checks of the procedural walker's gaits), a stopped sweep leaves a
// prefix that --resume completes to the uninterrupted file, and files of another sweep are
// refused.
#include "experiments/sweep.h"

#include <algorithm>

#include <chrono>
#include <fstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/motion/procedural_walker.h"
#include "gaitspace/physics/metrics.h"
#include "sweep_fixtures.h"
#include "temp_files.h"
#include "walks.h"

namespace gaitspace::experiments {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kNames = {"a", "b"};

PointResult Fake(const WeightPoint& p) { return testing::FakeEvaluate(p); }

std::vector<std::vector<double>> LineWeights(int n) {
  std::vector<std::vector<double>> w;
  for (int i = 0; i < n; ++i) w.push_back({1 - 0.1 * i, 0.1 * i});
  return w;
}

SweepOptions Options(const std::string& path, int jobs) {
  SweepOptions o;
  o.csv_path = path;
  o.jobs = jobs;
  return o;
}

TEST(SweepTest, InvalidOptionsAreRefused) {
  std::string e;
  EXPECT_FALSE(SweepOptions{}.IsValid(&e));
  SweepOptions o = Options(testing::FreshPath("x.csv"), 0);
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_THAT(e, HasSubstr("--jobs")) << e;
  EXPECT_FALSE(Sweep::Open(kNames, Fake, o).ok());
}

TEST(SweepTest, TheCsvIsTheSameBytesForAnyNumberOfJobs) {
  std::string first;
  for (const int jobs : {1, 2, 3, 8}) {
    const std::string path = testing::FreshPath("jobs" + std::to_string(jobs) + ".csv");
    Expected<Sweep> s = Sweep::Open(kNames, Fake, Options(path, jobs));
    ASSERT_TRUE(s.ok()) << s.error();
    Expected<Sweep::Outcome> out = s->Run(LineWeights(25));
    ASSERT_TRUE(out.ok()) << out.error();
    EXPECT_FALSE(out->stopped);
    ASSERT_EQ(out->results.size(), 25u);
    for (size_t i = 0; i < out->results.size(); ++i) EXPECT_EQ(out->results[i].id, static_cast<int>(i));
    EXPECT_EQ(s->counts().plausible, 6);
    EXPECT_EQ(s->counts().implausible, 19);
    EXPECT_EQ(s->counts().rollouts, 25);
    if (first.empty()) first = testing::FileBytes(path);
    EXPECT_EQ(testing::FileBytes(path), first) << "jobs " << jobs;
  }
}

TEST(SweepTest, AStoppedSweepLeavesAPrefixThatResumeCompletes) {
  const std::string whole = testing::FreshPath("whole.csv"), part = testing::FreshPath("part.csv");
  {
    Expected<Sweep> s = Sweep::Open(kNames, Fake, Options(whole, 2));
    ASSERT_TRUE(s.ok()) << s.error();
    ASSERT_TRUE(s->Run(LineWeights(12)).ok());
  }
  std::atomic<bool> stop{false};
  {
    SweepOptions o = Options(part, 3);
    o.stop = &stop;
    o.progress = [&](const SweepProgress& p) {
      if (p.done == 4) stop = true;
    };
    Expected<Sweep> s = Sweep::Open(kNames, Fake, o);
    ASSERT_TRUE(s.ok()) << s.error();
    Expected<Sweep::Outcome> out = s->Run(LineWeights(12));
    ASSERT_TRUE(out.ok()) << out.error();
    EXPECT_TRUE(out->stopped);
    EXPECT_GE(out->results.size(), 4u);
    EXPECT_LT(out->results.size(), 12u);
  }
  EXPECT_EQ(testing::FileBytes(whole).rfind(testing::FileBytes(part), 0), 0u);  // a prefix
  // Not without --resume.
  Expected<Sweep> refused = Sweep::Open(kNames, Fake, Options(part, 1));
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(refused.error(), HasSubstr("--resume")) << refused.error();
  SweepOptions o = Options(part, 1);
  o.resume = true;
  Expected<Sweep> s = Sweep::Open(kNames, Fake, o);
  ASSERT_TRUE(s.ok()) << s.error();
  Expected<Sweep::Outcome> out = s->Run(LineWeights(12));
  ASSERT_TRUE(out.ok()) << out.error();
  EXPECT_EQ(out->results.size(), 12u);
  EXPECT_GE(s->counts().resumed, 4);
  EXPECT_EQ(s->counts().resumed + s->counts().rollouts, 12);
  EXPECT_TRUE(s->Finish().ok());
  EXPECT_EQ(testing::FileBytes(part), testing::FileBytes(whole));
}

TEST(SweepTest, AnEmptyFileIsResumedAsANewSweep) {
  const std::string path = testing::FreshPath("empty.csv");
  { std::ofstream touch(path); }
  SweepOptions o = Options(path, 1);
  o.resume = true;
  Expected<Sweep> s = Sweep::Open(kNames, Fake, o);
  ASSERT_TRUE(s.ok()) << s.error();
  ASSERT_TRUE(s->Run(LineWeights(2)).ok());
  EXPECT_EQ(s->counts().rollouts, 2);
  EXPECT_EQ(testing::FileBytes(path).rfind("id,key,w_a,w_b,", 0), 0u);
}

TEST(SweepTest, AnotherSweepsFileIsRefusedOnResume) {
  const std::string path = testing::FreshPath("other.csv");
  {
    Expected<Sweep> s = Sweep::Open(kNames, Fake, Options(path, 1));
    ASSERT_TRUE(s.ok()) << s.error();
    ASSERT_TRUE(s->Run(LineWeights(3)).ok());
  }
  SweepOptions o = Options(path, 1);
  o.resume = true;
  Expected<Sweep> names = Sweep::Open({"a", "c"}, Fake, o);
  ASSERT_FALSE(names.ok());
  EXPECT_THAT(names.error(), HasSubstr("header")) << names.error();
  Expected<Sweep> s = Sweep::Open(kNames, Fake, o);
  ASSERT_TRUE(s.ok()) << s.error();
  Expected<Sweep::Outcome> other = s->Run({{0.5, 0.5}});
  ASSERT_FALSE(other.ok());
  EXPECT_THAT(other.error(), HasSubstr("another sweep")) << other.error();
  Expected<Sweep> shorter = Sweep::Open(kNames, Fake, o);
  ASSERT_TRUE(shorter.ok());
  ASSERT_TRUE(shorter->Run(LineWeights(2)).ok());
  EXPECT_FALSE(shorter->Finish().ok());  // row 2 is no point of this sweep
}

TEST(SweepTest, ResumeRefusesAFileWrittenWithOtherOptions) {
  const std::string path = testing::FreshPath("meta.csv");
  SweepOptions o = Options(path, 1);
  o.metadata = MakeSweepMetadata(10, "set", physics::DefaultThresholds());
  {
    Expected<Sweep> s = Sweep::Open(kNames, Fake, o);
    ASSERT_TRUE(s.ok()) << s.error();
    ASSERT_TRUE(s->Run(LineWeights(2)).ok());
  }
  EXPECT_EQ(testing::FileBytes(path).rfind(o.metadata.Line() + "\nid,key,", 0), 0u);
  o.resume = true;
  o.metadata = MakeSweepMetadata(2, "set", physics::DefaultThresholds());
  Expected<Sweep> cycles = Sweep::Open(kNames, Fake, o);
  ASSERT_FALSE(cycles.ok());
  EXPECT_THAT(cycles.error(), HasSubstr("--cycles differs")) << cycles.error();
  o.metadata = MakeSweepMetadata(10, "another set", physics::DefaultThresholds());
  Expected<Sweep> set = Sweep::Open(kNames, Fake, o);
  ASSERT_FALSE(set.ok());
  EXPECT_THAT(set.error(), HasSubstr("gait set file")) << set.error();
  o.metadata = MakeSweepMetadata(10, "set", physics::DefaultThresholds());
  EXPECT_TRUE(Sweep::Open(kNames, Fake, o).ok());
  // A file from before the metadata line: refused, saying so.
  const std::string old_path = testing::FreshPath("old.csv");
  {
    Expected<Sweep> s = Sweep::Open(kNames, Fake, Options(old_path, 1));
    ASSERT_TRUE(s.ok()) << s.error();
  }
  o.csv_path = old_path;
  Expected<Sweep> old = Sweep::Open(kNames, Fake, o);
  ASSERT_FALSE(old.ok());
  EXPECT_THAT(old.error(), HasSubstr("old.csv:1: no metadata line")) << old.error();
}

TEST(SweepTest, AShardEvaluatesOnlyItsIdsAndResumes) {
  const std::string path = testing::FreshPath("shard.csv");
  SweepOptions o = Options(path, 2);
  o.shard_index = 1;
  o.shard_count = 3;
  {
    Expected<Sweep> s = Sweep::Open(kNames, Fake, o);
    ASSERT_TRUE(s.ok()) << s.error();
    Expected<Sweep::Outcome> out = s->Run(LineWeights(10));
    ASSERT_TRUE(out.ok()) << out.error();
    std::vector<int> ids;
    for (const PointResult& r : out->results) ids.push_back(r.id);
    EXPECT_EQ(ids, (std::vector<int>{1, 4, 7}));
    EXPECT_EQ(s->next_id(), 10);
  }
  o.resume = true;
  Expected<Sweep> s = Sweep::Open(kNames, Fake, o);
  ASSERT_TRUE(s.ok()) << s.error();
  ASSERT_TRUE(s->Run(LineWeights(10)).ok());
  EXPECT_EQ(s->counts().resumed, 3);
  EXPECT_EQ(s->counts().rollouts, 0);
  SweepOptions bad = o;
  bad.shard_index = 3;
  std::string e;
  EXPECT_FALSE(bad.IsValid(&e));
  EXPECT_THAT(e, HasSubstr("--shard")) << e;
}

gait::GaitSet WalkerSet() { return testing::WalkerSet(); }

TEST(SweepTest, RealChecksAreBitIdenticalForOneAndTwoJobs) {
  controllers::JudgeOptions judge;
  judge.check.reference.cycles = 2;
  // The default verdict: the forward tier's rollouts, too, must not depend on the thread count.
  Expected<BlendEvaluator> ev = BlendEvaluator::Create(WalkerSet(), judge);
  ASSERT_TRUE(ev.ok()) << ev.error();
  EXPECT_EQ(ev->gait_names(), (std::vector<std::string>{"normal", "tired"}));
  const std::vector<std::vector<double>> weights = {{1, 0}, {0.5, 0.5}, {0, 1}, {-0.5, 1.5}, {0, 0}};
  std::string first;
  for (const int jobs : {1, 2}) {
    const std::string path = testing::FreshPath("real" + std::to_string(jobs) + ".csv");
    Expected<Sweep> s = Sweep::Open(
        ev->gait_names(), [&](const WeightPoint& p) { return ev->Evaluate(p); }, Options(path, jobs));
    ASSERT_TRUE(s.ok()) << s.error();
    Expected<Sweep::Outcome> out = s->Run(weights);
    ASSERT_TRUE(out.ok()) << out.error();
    ASSERT_EQ(out->results.size(), weights.size());
    const std::span<const physics::MetricInfo> all = physics::AllMetrics();
    const size_t assist = std::find_if(all.begin(), all.end(), [](const physics::MetricInfo& m) {
                            return m.name == "assist_force_mean_bw";
                          }) - all.begin();
    ASSERT_LT(assist, all.size());
    for (const PointResult& r : out->results) {
      EXPECT_NE(r.verdict, PointVerdict::kError) << r.key << ": " << (r.reasons.empty() ? "" : r.reasons[0]);
      EXPECT_TRUE(r.metrics[0].has_value()) << r.key;
      if (r.verdict != PointVerdict::kUnstable) {
        EXPECT_TRUE(r.metrics[assist].has_value()) << r.key << ": no forward tier";
      }
    }
    if (first.empty()) first = testing::FileBytes(path);
    EXPECT_EQ(testing::FileBytes(path), first);
  }
}

TEST(SweepTest, ABlendThatIsNoWalkIsAnErrorRowNotACrash) {
  controllers::JudgeOptions judge;
  judge.check.reference.cycles = 1;
  judge.forward.reset();
  Expected<BlendEvaluator> ev = BlendEvaluator::Create(WalkerSet(), judge);
  ASSERT_TRUE(ev.ok()) << ev.error();
  // Far enough along (slow - average) that the blend's stride frequency goes negative.
  const PointResult r = ev->Evaluate(MakePoint(0, ev->gait_names(), {-200, 200}));
  EXPECT_EQ(r.verdict, PointVerdict::kError);
  ASSERT_EQ(r.reasons.size(), 1u);
  EXPECT_THAT(r.reasons[0], HasSubstr("blend")) << r.reasons[0];
}

}  // namespace
}  // namespace gaitspace::experiments
