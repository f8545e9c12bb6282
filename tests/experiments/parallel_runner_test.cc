// parallel_runner.h: results arrive in index order for any number of threads, and a delivery
// that refuses its result (a row the disk cannot take) stops the run with nothing after it.
#include "experiments/parallel_runner.h"

#include <vector>

#include <gtest/gtest.h>

namespace gaitspace::experiments {
namespace {

TEST(ParallelRunnerTest, DeliversInIndexOrderForAnyThreadCount) {
  for (const int jobs : {1, 2, 5}) {
    std::vector<int> got;
    ParallelRun<int> run;
    run.count = 40;
    run.jobs = jobs;
    run.evaluate = [](int i) { return i * i; };
    run.deliver = [&](int i, int&& r) {
      EXPECT_EQ(r, i * i);
      got.push_back(i);
      return true;
    };
    EXPECT_EQ(RunInOrder(run), 40) << "jobs " << jobs;
    std::vector<int> want(40);
    for (int i = 0; i < 40; ++i) want[static_cast<size_t>(i)] = i;
    EXPECT_EQ(got, want) << "jobs " << jobs;
  }
}

TEST(ParallelRunnerTest, ARefusedDeliveryStopsTheRunAfterIt) {
  for (const int jobs : {1, 2, 5}) {
    std::vector<int> got;
    ParallelRun<int> run;
    run.count = 1000;
    run.jobs = jobs;
    run.evaluate = [](int i) { return i; };
    run.deliver = [&](int i, int&&) {
      got.push_back(i);
      return i < 6;  // index 6 cannot be saved
    };
    EXPECT_EQ(RunInOrder(run), 7) << "jobs " << jobs;
    ASSERT_EQ(got.size(), 7u) << "jobs " << jobs;
    EXPECT_EQ(got.back(), 6);
  }
}

}  // namespace
}  // namespace gaitspace::experiments
