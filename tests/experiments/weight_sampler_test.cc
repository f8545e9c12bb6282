// weight_sampler.h: every invalid input first, then counts, endpoints, keys and the Halton
// sequence's determinism.
#include "experiments/weight_sampler.h"

#include <cmath>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gaitspace::experiments {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kNames = {"normal", "tired", "proud"};

SamplerOptions Line(double lo, double hi, double step) {
  SamplerOptions o;
  o.kind = SamplerKind::kLine;
  o.gaits = {"normal", "tired"};
  o.range = {lo, hi, step};
  return o;
}

TEST(WeightSamplerTest, InvalidOptionsAreRefused) {
  std::string e;
  EXPECT_TRUE(Line(0, 1, 0.1).IsValid(&e)) << e;
  SamplerOptions o = Line(0, 1, 0.1);
  o.gaits = {"normal"};
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_THAT(e, HasSubstr("--line")) << e;
  o = Line(0, 1, 0.1);
  o.gaits = {"normal", "normal"};
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_FALSE(Line(1, 0, 0.1).IsValid(&e));
  EXPECT_THAT(e, HasSubstr("empty")) << e;
  EXPECT_FALSE(Line(0, 1, 0).IsValid(&e));
  EXPECT_FALSE(Line(0, 1, -0.1).IsValid(&e));
  EXPECT_FALSE(Line(0, std::nan(""), 0.1).IsValid(&e));
  EXPECT_FALSE(Line(0, 1e9, 1e-3).IsValid(&e));
  EXPECT_THAT(e, HasSubstr("more than")) << e;
  o = SamplerOptions{};
  o.kind = SamplerKind::kHalton;
  o.range = {-1, 2, 0};
  EXPECT_FALSE(o.IsValid(&e));  // count 0
  o.count = 5;
  EXPECT_TRUE(o.IsValid(&e)) << e;  // no step needed
  o.kind = SamplerKind::kGrid;
  o.gaits = {"normal", "tired"};
  o.range = {0, 1000, 1};
  EXPECT_FALSE(o.IsValid(&e));  // 1001^2 points
}

TEST(WeightSamplerTest, UnknownGaitIsAnErrorListingTheSet) {
  SamplerOptions o = Line(0, 1, 0.5);
  o.gaits = {"normal", "sleepy"};
  Expected<std::vector<WeightPoint>> p = SamplePoints(kNames, o);
  ASSERT_FALSE(p.ok());
  EXPECT_THAT(p.error(), HasSubstr("'sleepy'")) << p.error();
  EXPECT_THAT(p.error(), HasSubstr("normal, tired, proud")) << p.error();
}

TEST(WeightSamplerTest, ParseIntervalReadsSignedNumbers) {
  WeightRange r;
  ASSERT_TRUE(ParseInterval("-1:2.5", "--range", &r).ok());
  EXPECT_EQ(r.lo, -1);
  EXPECT_EQ(r.hi, 2.5);
  ASSERT_TRUE(ParseInterval("-1e-1:+3", "--range", &r).ok());
  EXPECT_EQ(r.lo, -0.1);
  for (const char* bad : {"", "1", "a:b", "1:", ":2", "1:2:3", "1;2"}) {
    Status st = ParseInterval(bad, "--range", &r);
    EXPECT_FALSE(st.ok()) << bad;
    if (!st.ok()) {
      EXPECT_THAT(st.error(), HasSubstr("--range"));
    }
  }
}

TEST(WeightSamplerTest, LineCountsEndpointsAndKeys) {
  Expected<std::vector<WeightPoint>> p = SamplePoints(kNames, Line(0, 1, 0.1));
  ASSERT_TRUE(p.ok()) << p.error();
  ASSERT_EQ(p->size(), 11u);  // both ends in, no drift
  EXPECT_EQ(p->front().weights, (std::vector<double>{1, 0, 0}));
  EXPECT_EQ(p->back().weights, (std::vector<double>{0, 1, 0}));
  EXPECT_EQ(p->front().key, "normal=1,tired=0,proud=0");
  EXPECT_EQ((*p)[3].key, "normal=0.7,tired=0.30000000000000004,proud=0");  // exact: 3 * 0.1
  for (size_t i = 0; i < p->size(); ++i) EXPECT_EQ((*p)[i].id, static_cast<int>(i));
  // Extrapolation on both sides.
  p = SamplePoints(kNames, Line(-0.5, 1.5, 0.5));
  ASSERT_TRUE(p.ok()) << p.error();
  ASSERT_EQ(p->size(), 5u);
  EXPECT_EQ(p->front().weights, (std::vector<double>{1.5, -0.5, 0}));
  EXPECT_EQ(p->back().weights, (std::vector<double>{-0.5, 1.5, 0}));
}

TEST(WeightSamplerTest, DirectionAndGrid) {
  SamplerOptions o;
  o.kind = SamplerKind::kDirection;
  o.gaits = {"proud"};
  o.range = {-1, 2, 0.5};
  Expected<std::vector<WeightPoint>> p = SamplePoints(kNames, o);
  ASSERT_TRUE(p.ok()) << p.error();
  ASSERT_EQ(p->size(), 7u);
  EXPECT_EQ(p->front().weights, (std::vector<double>{0, 0, -1}));
  EXPECT_EQ((*p)[2].key, "normal=0,tired=0,proud=0");  // the average
  o.kind = SamplerKind::kGrid;
  o.gaits = {"tired", "proud"};
  o.range = {0, 1, 0.5};
  p = SamplePoints(kNames, o);
  ASSERT_TRUE(p.ok()) << p.error();
  ASSERT_EQ(p->size(), 9u);
  EXPECT_EQ((*p)[1].weights, (std::vector<double>{0, 0, 0.5}));  // row-major: tired outer
  EXPECT_EQ((*p)[3].weights, (std::vector<double>{0, 0.5, 0}));
  EXPECT_EQ((*p)[8].weights, (std::vector<double>{0, 1, 1}));
}

TEST(WeightSamplerTest, NegativeZeroHasTheKeyOfZero) {
  EXPECT_EQ(MakePoint(0, kNames, {-0.0, 0.5, -1}).key, "normal=0,tired=0.5,proud=-1");
}

TEST(WeightSamplerTest, HaltonIsDeterministicAndFillsTheBox) {
  EXPECT_EQ(RadicalInverse(1, 2), 0.5);
  EXPECT_EQ(RadicalInverse(2, 2), 0.25);
  EXPECT_EQ(RadicalInverse(3, 2), 0.75);
  EXPECT_DOUBLE_EQ(RadicalInverse(1, 3), 1.0 / 3);
  EXPECT_DOUBLE_EQ(RadicalInverse(3, 3), 1.0 / 9);
  SamplerOptions o;
  o.kind = SamplerKind::kHalton;
  o.count = 64;
  o.range = {-1, 2, 0};
  Expected<std::vector<WeightPoint>> a = SamplePoints(kNames, o), b = SamplePoints(kNames, o);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), 64u);
  std::set<std::string> keys;
  int below[3] = {0, 0, 0};
  for (size_t i = 0; i < a->size(); ++i) {
    EXPECT_EQ((*a)[i].key, (*b)[i].key);
    keys.insert((*a)[i].key);
    for (size_t d = 0; d < 3; ++d) {
      EXPECT_GE((*a)[i].weights[d], -1.0);
      EXPECT_LT((*a)[i].weights[d], 2.0);
      below[d] += (*a)[i].weights[d] < 0.5;
    }
  }
  EXPECT_EQ(keys.size(), 64u);
  // Low discrepancy: each coordinate splits about evenly at the middle of the box.
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(below[d], 32, 3) << d;
  EXPECT_EQ((*a)[0].weights[0], -1 + 3 * 0.5);
}

}  // namespace
}  // namespace gaitspace::experiments
