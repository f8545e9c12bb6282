// weight_sampler.h: ranges, intervals, canonical keys and the radical inverse (the shapes that
// sample points are tested in weight_shape_test.cc).
#include "experiments/weight_sampler.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gaitspace::experiments {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kNames = {"normal", "tired", "proud"};

TEST(WeightSamplerTest, InvalidRangesAreRefused) {
  std::string e;
  EXPECT_TRUE((WeightRange{0, 1, 0.1}).IsValid(&e)) << e;
  EXPECT_FALSE((WeightRange{1, 0, 0.1}).IsValid(&e));
  EXPECT_THAT(e, HasSubstr("empty")) << e;
  EXPECT_FALSE((WeightRange{0, 1, 0}).IsValid(&e));
  EXPECT_FALSE((WeightRange{0, 1, -0.1}).IsValid(&e));
  EXPECT_FALSE((WeightRange{0, std::nan(""), 0.1}).IsValid(&e));
  EXPECT_FALSE((WeightRange{0, 1e9, 1e-3}).IsValid(&e));
  EXPECT_THAT(e, HasSubstr("more than")) << e;
  EXPECT_TRUE((WeightRange{-1, 2, 0}).IsValid(&e, /*needs_step=*/false)) << e;
}

TEST(WeightSamplerTest, RangeValuesDoNotDrift) {
  const WeightRange r{0, 1, 0.1};
  EXPECT_EQ(r.Count(), 11);  // both ends in
  EXPECT_EQ(r.At(10), 1.0);
  EXPECT_EQ(r.At(3), 3 * 0.1);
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

TEST(WeightSamplerTest, NegativeZeroHasTheKeyOfZero) {
  EXPECT_EQ(MakePoint(0, kNames, {-0.0, 0.5, -1}).key, "normal=0,tired=0.5,proud=-1");
}

TEST(WeightSamplerTest, RadicalInverseMirrorsTheDigits) {
  EXPECT_EQ(RadicalInverse(1, 2), 0.5);
  EXPECT_EQ(RadicalInverse(2, 2), 0.25);
  EXPECT_EQ(RadicalInverse(3, 2), 0.75);
  EXPECT_DOUBLE_EQ(RadicalInverse(1, 3), 1.0 / 3);
  EXPECT_DOUBLE_EQ(RadicalInverse(3, 3), 1.0 / 9);
}

}  // namespace
}  // namespace gaitspace::experiments
