// presets.h: both preset forms, every bad input named by file and line, and JUnit XML with one
// test case per preset and the reasons as failure text.
#include "experiments/presets.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gaitspace::experiments {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kNames = {"normal", "tired"};

TEST(PresetsTest, BadPresetsAreRefusedNamingFileAndLine) {
  auto error = [](std::string_view text) {
    Expected<std::vector<WeightPreset>> p = ParsePresets(text, "p.toml", kNames);
    return p.ok() ? std::string("ok") : p.error();
  };
  EXPECT_THAT(error(""), HasSubstr("no presets"));
  EXPECT_THAT(error("[presets]\nx = \"sleepy=1\"\n"), HasSubstr("p.toml:2: preset 'x': unknown gait 'sleepy'"));
  EXPECT_THAT(error("[presets]\nx = 1.5\n"), HasSubstr("p.toml:2: preset 'x': weights must be a string"));
  EXPECT_THAT(error("[presets]\nx = \"tired=abc\"\n"), HasSubstr("p.toml:2: preset 'x'"));
  EXPECT_THAT(error("[presets]\nx = \"tired=1\"\n[[preset]]\nname = \"x\"\nweights = \"tired=2\"\n"), HasSubstr("given twice"));
  EXPECT_THAT(error("[[preset]]\nname = \"y\"\nweight = \"tired=2\"\n"), HasSubstr("p.toml:3: preset.weight"));
  EXPECT_THAT(error("other = 1\n"), HasSubstr("p.toml:1: unknown key 'other'"));
  EXPECT_THAT(error("[presets\n"), HasSubstr("p.toml:1"));
}

TEST(PresetsTest, BothFormsGiveWeightsInTheSetsOrder) {
  Expected<std::vector<WeightPreset>> p = ParsePresets(
      "[presets]\ntired_strong = \"tired=1.5\"\n[[preset]]\nname = \"half\"\nweights = \"tired=0.5,normal=0.5\"\n", "p.toml",
      kNames);
  ASSERT_TRUE(p.ok()) << p.error();
  ASSERT_EQ(p->size(), 2u);
  EXPECT_EQ((*p)[0].name, "tired_strong");
  EXPECT_EQ((*p)[0].weights, (std::vector<double>{0, 1.5}));
  EXPECT_EQ((*p)[1].name, "half");
  EXPECT_EQ((*p)[1].weights, (std::vector<double>{0.5, 0.5}));
}

TEST(PresetsTest, JunitHasOneCasePerPresetAndReasonsAsFailureText) {
  const std::vector<WeightPreset> presets = {{"ok", {1, 0}}, {"bad <&>", {0, 2}}};
  PointResult a, b;
  a.key = "normal=1,tired=0";
  a.verdict = PointVerdict::kPlausible;
  b.key = "normal=0,tired=2";
  b.verdict = PointVerdict::kImplausible;
  b.reasons = {"skate_m_per_m 1.05 > max 0.45", "id_residual_mean_bw 0.5 > max 0.1"};
  const std::string x = JunitXml("gaitspace.presets.set", presets, {a, b});
  EXPECT_THAT(x, HasSubstr("<testsuite name=\"gaitspace.presets.set\" tests=\"2\" failures=\"1\" errors=\"0\">")) << x;
  EXPECT_THAT(x, HasSubstr("<testcase classname=\"gaitspace.presets.set\" name=\"bad &lt;&amp;&gt;\">")) << x;
  EXPECT_THAT(x, HasSubstr("<failure message=\"implausible\">skate_m_per_m 1.05 &gt; max 0.45\nid_residual_mean_bw 0.5 &gt; max 0.1\n</failure>"))
      << x;
  EXPECT_EQ(x.find("<failure", x.find("name=\"ok\"")), x.find("<failure"));  // only the second case fails
}

}  // namespace
}  // namespace gaitspace::experiments
