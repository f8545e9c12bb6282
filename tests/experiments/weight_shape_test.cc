// weight_shape.h: the registry, Parse and Format, invalid shapes and ranges, the points each kind
// samples (counts, endpoints, keys, Halton determinism), Locate on and off a shape, and labels.
#include "experiments/weight_shape.h"

#include <cmath>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gaitspace::experiments {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kNames = {"normal", "tired", "proud"};

WeightShape Shape(const char* kind, std::string_view argument) {
  const WeightShapeKind* k = FindWeightShape(kind);
  EXPECT_NE(k, nullptr) << kind;
  Expected<WeightShape> s = WeightShape::Parse(*k, argument);
  EXPECT_TRUE(s.ok()) << s.error();
  return s.ok() ? *s : WeightShape{};
}

std::vector<WeightPoint> Sample(const WeightShape& s, WeightRange r) {
  Expected<std::vector<WeightPoint>> p = s.Sample(kNames, r);
  EXPECT_TRUE(p.ok()) << p.error();
  return p.ok() ? *p : std::vector<WeightPoint>{};
}

TEST(WeightShapeTest, RegistryIsComplete) {
  std::set<std::string_view> names;
  for (const WeightShapeKind& k : AllWeightShapes()) {
    EXPECT_TRUE(names.insert(k.name).second) << k.name;
    EXPECT_TRUE(k.sample && k.locate && k.labels) << k.name;
    EXPECT_EQ(k.plot_help.empty(), k.dims == 0) << k.name;  // only curves and surfaces plot
    EXPECT_EQ(FindWeightShape(k.name), &k);
  }
  EXPECT_EQ(FindWeightShape("limits"), nullptr);
  EXPECT_EQ(WeightShapeFlags(), "--line, --direction, --grid, --samples");
  EXPECT_EQ(WeightShapeFlags(true), "--line, --direction, --grid");
  EXPECT_EQ(PlotShapeChoices(), "--line A:B, --direction G or --grid A,B");
}

TEST(WeightShapeTest, FormatGivesTheParsedArgumentBack) {
  for (const auto& [kind, text] : std::vector<std::pair<const char*, const char*>>{
           {"line", "normal:tired"}, {"direction", "proud"}, {"grid", "tired,proud"}, {"samples", "64"}}) {
    const WeightShape s = Shape(kind, text);
    EXPECT_EQ(s.Format(), text);
    EXPECT_EQ(s.Args(), (std::vector<std::string>{"--" + std::string(kind), text}));
  }
}

TEST(WeightShapeTest, MalformedArgumentsNameTheFlag) {
  auto error = [](const char* kind, std::string_view text) {
    Expected<WeightShape> s = WeightShape::Parse(*FindWeightShape(kind), text);
    return s.ok() ? std::string("ok") : s.error();
  };
  EXPECT_EQ(error("line", "normal"), "--line: 'normal' is not A:B");
  EXPECT_EQ(error("line", "a:b:c"), "--line: 'a:b:c' is not A:B");
  EXPECT_EQ(error("line", "a:"), "--line: 'a:' is not A:B");
  EXPECT_EQ(error("line", "a:a"), "--line: 'a:a' names one gait twice");
  EXPECT_EQ(error("grid", "a:b"), "--grid: 'a:b' is not A,B");
  EXPECT_EQ(error("direction", ""), "--direction: '' is not G");
  EXPECT_EQ(error("samples", "x"), "--samples: 'x' is not N");
  EXPECT_THAT(error("samples", "0"), HasSubstr("must be in 1..1000000"));
  EXPECT_EQ(error("direction", "a:b"), "ok");  // one name, whatever it holds
}

TEST(WeightShapeTest, InvalidRangesAndUnknownGaitsAreRefused) {
  std::string e;
  const WeightShape line = Shape("line", "normal:tired");
  EXPECT_TRUE(line.IsValid({0, 1, 0.1}, &e)) << e;
  EXPECT_FALSE(line.IsValid({1, 0, 0.1}, &e));
  EXPECT_THAT(e, HasSubstr("--range: ")) << e;
  EXPECT_FALSE(line.IsValid({0, 1, 0}, &e));  // a curve needs a step
  EXPECT_TRUE(Shape("samples", "5").IsValid({-1, 2, 0}, &e)) << e;  // points need none
  EXPECT_FALSE(Shape("grid", "normal,tired").IsValid({0, 1000, 1}, &e));  // 1001^2 points
  EXPECT_EQ(e, "--grid: more than 1000000 points");
  Expected<std::vector<WeightPoint>> p = Shape("line", "normal:sleepy").Sample(kNames, {0, 1, 0.5});
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error(), "--line: unknown gait 'sleepy' (the set has: normal, tired, proud)");
  const std::vector<std::string> many(40, "g");
  EXPECT_THAT(Shape("samples", "3").Sample(many, {0, 1, 0}).error(), HasSubstr("--samples: at most 32 gaits"));
}

TEST(WeightShapeTest, LineCountsEndpointsAndKeys) {
  std::vector<WeightPoint> p = Sample(Shape("line", "normal:tired"), {0, 1, 0.1});
  ASSERT_EQ(p.size(), 11u);  // both ends in, no drift
  EXPECT_EQ(p.front().weights, (std::vector<double>{1, 0, 0}));
  EXPECT_EQ(p.back().weights, (std::vector<double>{0, 1, 0}));
  EXPECT_EQ(p.front().key, "normal=1,tired=0,proud=0");
  EXPECT_EQ(p[3].key, "normal=0.7,tired=0.30000000000000004,proud=0");  // exact: 3 * 0.1
  for (size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p[i].id, static_cast<int>(i));
  p = Sample(Shape("line", "normal:tired"), {-0.5, 1.5, 0.5});  // extrapolation on both sides
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p.front().weights, (std::vector<double>{1.5, -0.5, 0}));
  EXPECT_EQ(p.back().weights, (std::vector<double>{-0.5, 1.5, 0}));
}

TEST(WeightShapeTest, DirectionAndGrid) {
  std::vector<WeightPoint> p = Sample(Shape("direction", "proud"), {-1, 2, 0.5});
  ASSERT_EQ(p.size(), 7u);
  EXPECT_EQ(p.front().weights, (std::vector<double>{0, 0, -1}));
  EXPECT_EQ(p[2].key, "normal=0,tired=0,proud=0");  // the average
  p = Sample(Shape("grid", "tired,proud"), {0, 1, 0.5});
  ASSERT_EQ(p.size(), 9u);
  EXPECT_EQ(p[1].weights, (std::vector<double>{0, 0, 0.5}));  // row-major: tired outer
  EXPECT_EQ(p[3].weights, (std::vector<double>{0, 0.5, 0}));
  EXPECT_EQ(p[8].weights, (std::vector<double>{0, 1, 1}));
}

TEST(WeightShapeTest, HaltonIsDeterministicAndFillsTheBox) {
  const WeightShape s = Shape("samples", "64");
  const std::vector<WeightPoint> a = Sample(s, {-1, 2, 0}), b = Sample(s, {-1, 2, 0});
  ASSERT_EQ(a.size(), 64u);
  std::set<std::string> keys;
  int below[3] = {0, 0, 0};
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key, b[i].key);
    keys.insert(a[i].key);
    for (size_t d = 0; d < 3; ++d) {
      EXPECT_GE(a[i].weights[d], -1.0);
      EXPECT_LT(a[i].weights[d], 2.0);
      below[d] += a[i].weights[d] < 0.5;
    }
  }
  EXPECT_EQ(keys.size(), 64u);
  // Low discrepancy: each coordinate splits about evenly at the middle of the box.
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(below[d], 32, 3) << d;
  EXPECT_EQ(a[0].weights[0], -1 + 3 * 0.5);
}

TEST(WeightShapeTest, EverySampledPointLiesOnItsShapeAtItsParameters) {
  for (const auto& [kind, text] : std::vector<std::pair<const char*, const char*>>{
           {"line", "proud:normal"}, {"direction", "tired"}, {"grid", "proud,tired"}}) {
    const WeightShape s = Shape(kind, text);
    const WeightRange r{-1, 2, 0.25};
    const std::vector<int> cols = *s.Columns(kNames);
    const std::vector<WeightPoint> points = Sample(s, r);
    for (size_t i = 0; i < points.size(); ++i) {
      const auto p = s.Locate(cols, points[i].weights);
      ASSERT_TRUE(p.has_value()) << kind << " " << points[i].key;
      const int n = r.Count();
      const double t = s.kind->dims == 2 ? r.At(static_cast<int>(i) % n) : r.At(static_cast<int>(i));
      EXPECT_EQ((*p)[s.kind->dims - 1], t) << kind << " " << points[i].key;
    }
  }
}

TEST(WeightShapeTest, PointsOffTheShapeAreNotOnIt) {
  const WeightShape line = Shape("line", "normal:tired");
  const std::vector<int> cols = *line.Columns(kNames);
  EXPECT_TRUE(line.Contains(cols, std::vector<double>{0.25, 0.75, 0}));
  EXPECT_FALSE(line.Contains(cols, std::vector<double>{0.25, 0.5, 0}));   // off the line
  EXPECT_FALSE(line.Contains(cols, std::vector<double>{0.25, 0.75, 0.1}));  // another weight
  const WeightShape dir = Shape("direction", "proud");
  EXPECT_TRUE(dir.Contains(*dir.Columns(kNames), std::vector<double>{0, 0, -3}));
  EXPECT_FALSE(dir.Contains(*dir.Columns(kNames), std::vector<double>{0, 1e-12, 1}));
  const WeightShape halton = Shape("samples", "4");
  EXPECT_FALSE(halton.Contains({}, std::vector<double>{0, 0, 0}));  // scattered points: no shape
}

TEST(WeightShapeTest, LabelsNameTheGaits) {
  EXPECT_EQ(Shape("line", "a:b").Labels().name, "a -> b");
  EXPECT_EQ(Shape("line", "a:b").Labels().caption, "line a:b");
  EXPECT_EQ(Shape("direction", "a").Labels().name, "w_a");
  const ShapeLabels grid = Shape("grid", "a,b").Labels();
  EXPECT_EQ(grid.name, "a x b");
  EXPECT_EQ(grid.caption, "grid a,b");
  ASSERT_EQ(grid.markers.size(), 3u);
  EXPECT_EQ(grid.markers[2].label, "b");
  EXPECT_EQ(grid.markers[2].y, 1);
  ASSERT_EQ(grid.segments.size(), 1u);
}

}  // namespace
}  // namespace gaitspace::experiments
