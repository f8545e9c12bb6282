// experiment_config.h: bad configs named by file, line and key; the shipped configs parse; the
// commands an experiment runs.
#include "experiments/experiment_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "test_paths.h"

namespace gaitspace::experiments {
namespace {

using ::testing::HasSubstr;

Expected<ExperimentConfig> Parse(std::string_view text) { return ParseExperimentConfig(text, "e.toml", "/cfg", "/shared"); }

std::string ErrorOf(std::string_view text) {
  Expected<ExperimentConfig> c = Parse(text);
  return c.ok() ? "ok" : c.error();
}

constexpr char kMinimal[] = "name = \"x\"\n[set]\nfile = \"s.json\"\n[sweep]\nmode = \"limits\"\n";

TEST(ExperimentConfigTest, BadConfigsAreRefusedNamingFileLineAndKey) {
  EXPECT_THAT(ErrorOf("[set]\nfile = \"s.json\"\n[sweep]\nmode = \"limits\"\n"), HasSubstr("e.toml:1: name"));
  EXPECT_THAT(ErrorOf("name = \"x\"\n[sweep]\nmode = \"limits\"\n"), HasSubstr("[set]: missing"));
  EXPECT_THAT(ErrorOf("name = \"x\"\n[set]\nfile = \"s.json\"\nclips = [\"a\"]\n[sweep]\nmode = \"limits\"\n"), HasSubstr("exactly one of clips and file"));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "cycle = 3\n"), HasSubstr("e.toml:6: unknown key 'sweep.cycle'"));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "cycles = \"3\"\n"), HasSubstr("e.toml:6: sweep.cycles: expected a whole number"));
  // Beyond an int it is refused, not wrapped (2^32 + 1 would read as 1).
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "cycles = 4294967297\n"), HasSubstr("e.toml:6: sweep.cycles: expected a whole number in int range"));
  EXPECT_THAT(ErrorOf("name = \"x\"\n[set]\nfile = \"s.json\"\n[sweep]\nmode = \"grid\"\ngaits = [\"a\"]\n"), HasSubstr("needs 2 gaits"));
  EXPECT_THAT(ErrorOf("name = \"x\"\n[set]\nfile = \"s.json\"\n[sweep]\nmode = \"spiral\"\n"), HasSubstr("sweep.mode"));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "[plots]\nmetrics = [\"speed\"]\n"), HasSubstr("unknown metric 'speed'"));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "[plots]\nformats = [\"gif\"]\n"), HasSubstr("expected svg or png"));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "[export]\nmargin = 1\n"), HasSubstr("unknown key 'export.margin'"));
  EXPECT_THAT(ErrorOf("name = \n"), HasSubstr("e.toml:1"));
  EXPECT_THAT(ErrorOf(std::string(kMinimal) + "controller = \"pd\"\n"), HasSubstr("e.toml:4: sweep.controller: expected whole_body or none"));
}

TEST(ExperimentConfigTest, TheShippedConfigsParse) {
  for (const char* name : {"extrapolation_limits", "filtered_set"}) {
    Expected<ExperimentConfig> c =
        ReadExperimentConfig(gaitspace::testing::SourceDir() + "/experiments/" + name + ".toml");
    ASSERT_TRUE(c.ok()) << c.error();
    EXPECT_EQ(c->name, name);
    ASSERT_EQ(c->clip_globs.size(), 1u);
    EXPECT_THAT(c->clip_globs[0], HasSubstr("bandai-namco-walk/*.bvh"));
  }
}

// "{shared}" alone (found by fuzzing: it threw out of a substring) is the shared folder itself.
TEST(ExperimentConfigTest, TheSharedPlaceholderAloneOrWithASlashResolves) {
  for (const char* clip : {"{shared}", "{shared}/", "{shared}//w.bvh", "{shared}w.bvh"}) {
    Expected<ExperimentConfig> c = Parse(std::string("name = \"g\"\n[set]\nclips = [\"") + clip +
                                         "\"]\n[sweep]\nmode = \"limits\"\n");
    ASSERT_TRUE(c.ok()) << clip << ": " << c.error();
    EXPECT_EQ(c->clip_globs[0].rfind("/shared", 0), 0u) << clip << " -> " << c->clip_globs[0];
  }
}

TEST(ExperimentConfigTest, StepsAreTheCommandsAUserWouldType) {
  Expected<ExperimentConfig> c = Parse(
      "name = \"g\"\n[set]\nclips = [\"{shared}/w/*.bvh\"]\n[sweep]\nmode = \"grid\"\ngaits = [\"a\", \"b\"]\n"
      "range = [-1, 2.5]\nstep = 0.25\ncycles = 4\n[plots]\nmetrics = [\"skate_m_per_m\"]\n[export]\nmin_margin = 0.1\n");
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_EQ(c->clip_globs[0], "/shared/w/*.bvh");
  const std::vector<ExperimentStep> fit = SetUpSteps(*c, {"/shared/w/a.bvh"}, "/out");
  ASSERT_EQ(fit.size(), 1u);
  EXPECT_EQ(fit[0].args, (std::vector<std::string>{"fit", "/shared/w/a.bvh", "-o", "/out/set.json"}));
  const std::vector<ExperimentStep> steps = SweepSteps(*c, {"a", "b"}, "/out", true);
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[0].args, (std::vector<std::string>{"sweep", "/out/set.json", "--grid", "a,b", "--range", "-1:2.5", "--step",
                                                     "0.25", "--cycles", "4", "-o", "/out/results.csv", "--summary",
                                                     "/out/summary.json", "--resume"}));
  EXPECT_EQ(steps[1].args, (std::vector<std::string>{"plot", "/out/results.csv", "--metric", "skate_m_per_m", "-o",
                                                     "/out/skate_m_per_m.svg", "--grid", "a,b"}));
  EXPECT_EQ(steps[2].args, (std::vector<std::string>{"export", "/out/results.csv", "--plausible", "-o", "/out/export",
                                                     "--set", "/out/set.json", "--min-margin", "0.1"}));
  Expected<ExperimentConfig> lim = Parse(std::string(kMinimal) + "origin = \"n\"\n[plots]\nmetrics = [\"skate_m_per_m\"]\n");
  ASSERT_TRUE(lim.ok()) << lim.error();
  const std::vector<ExperimentStep> ls = SweepSteps(*lim, {"n", "t", "u"}, "/o", false);
  ASSERT_EQ(ls.size(), 3u);  // the sweep and one line plot per other gait
  EXPECT_EQ(ls[1].args.back(), "n:t");
  EXPECT_EQ(ls[2].args[5], "/o/line_n_u_skate_m_per_m.svg");
  EXPECT_EQ(lim->set_file, "/cfg/s.json");
  // The forward tier is the sweep's default; a config can turn it off, and says so on the command line.
  EXPECT_EQ(std::count(ls[0].args.begin(), ls[0].args.end(), "--controller"), 0);
  Expected<ExperimentConfig> fast = Parse(std::string(kMinimal) + "controller = \"none\"\n");
  ASSERT_TRUE(fast.ok()) << fast.error();
  const std::vector<std::string> args = SweepSteps(*fast, {"n", "t"}, "/o", false)[0].args;
  const auto at = std::find(args.begin(), args.end(), "--controller");
  ASSERT_NE(at, args.end());
  EXPECT_EQ(*(at + 1), "none");
}

}  // namespace
}  // namespace gaitspace::experiments
