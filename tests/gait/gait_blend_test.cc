// Blending (gait_blend.h): weight parsing and blend errors first, then the formula
// P = (1 - sum w) p_avg + sum w_i p_i for postures, frequency and speed, and L = v / f.
#include "gaitspace/gait/gait_blend.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "walks.h"

#include "gaitspace/gait/gait_sampling.h"
#include "gaitspace/gait/phase_alignment.h"
#include "gaitspace/motion/procedural_walker.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

using testing::PhaseDistance;
motion::Motion Walk(const std::string& style) { return testing::Walk(*motion::WalkStyleByName(style), 4, 30); }

// normal, brisk (paper form) and slow (three harmonics per component) in one posture space.
const GaitSet& ThreeGaits() {
  static const GaitSet* set = [] {
    auto* s = new GaitSet;
    std::shared_ptr<const PostureSpace> space;
    for (const char* name : {"normal", "brisk", "slow"}) {
      GaitFitOptions o;
      o.name = name;
      o.space = space;
      if (std::string(name) == "slow") o.harmonics = 3;
      Expected<GaitModel> g = FitGait(Walk(name), o);
      EXPECT_TRUE(g.ok()) << g.error();
      if (!space) space = g->space;
      EXPECT_TRUE(s->Add(std::move(g).value()).ok());
    }
    return s;
  }();
  return *set;
}

std::vector<double> Phases() {
  std::vector<double> p;
  for (int i = 0; i < 40; ++i) p.push_back(i / 40.0 + 0.0037);
  return p;
}

// Max |a - b| over the phases, relative to the largest posture value.
double MaxDifference(const PostureSeries& a, const PostureSeries& b) {
  double d = 0;
  for (double p : Phases()) d = std::max(d, (a.Evaluate(p) - b.Evaluate(p)).cwiseAbs().maxCoeff());
  return d;
}

PostureSeries Blend(const std::vector<double>& w) {
  Expected<PostureSeries> s = BlendGaits(ThreeGaits(), w);
  EXPECT_TRUE(s.ok()) << s.error();
  return std::move(s).value();
}

TEST(GaitBlendTest, ParseWeightsRejectsMalformedItems) {
  struct Case {
    const char* text;
    const char* expect;  // part of the message
  };
  for (const Case& c :
       {Case{"a", "'a' is not NAME=WEIGHT"}, Case{"=1", "'=1' is not NAME=WEIGHT"},
        Case{"a=x", "weight 'x' of 'a' is not a number"}, Case{"a=nan", "weight 'nan' of 'a' is not a number"},
        Case{"a=inf", "weight 'inf' of 'a' is not a number"}, Case{"a=-inf", "is not a number"},
        Case{"a=", "weight '' of 'a' is not a number"}, Case{"a=1x", "weight '1x' of 'a' is not a number"},
        Case{"a=1 ", "is not a number"}, Case{"a=1,b", "'b' is not NAME=WEIGHT"},
        Case{"a=1,,b=2", "'' is not NAME=WEIGHT"}, Case{"", "no NAME=WEIGHT given"},
        Case{"a=1e999", "is not a number"}}) {
    Expected<std::vector<GaitWeight>> w = ParseWeights(c.text);
    ASSERT_FALSE(w.ok()) << "'" << c.text << "'";
    EXPECT_THAT(w.error(), HasSubstr("--weights")) << w.error();
    EXPECT_THAT(w.error(), HasSubstr(c.expect)) << "'" << c.text << "': " << w.error();
  }
}

TEST(GaitBlendTest, ParseWeightsReadsNamesAndFiniteNumbers) {
  Expected<std::vector<GaitWeight>> w = ParseWeights("normal=0.5,tired=-1.25,x=+2,y=1e-3,z=0");
  ASSERT_TRUE(w.ok()) << w.error();
  ASSERT_EQ(w->size(), 5u);
  const std::vector<std::pair<std::string, double>> expect = {
      {"normal", 0.5}, {"tired", -1.25}, {"x", 2.0}, {"y", 1e-3}, {"z", 0.0}};
  for (size_t i = 0; i < expect.size(); ++i) {
    EXPECT_EQ((*w)[i].name, expect[i].first);
    EXPECT_EQ((*w)[i].weight, expect[i].second);
  }
  // Names are taken as written (BlendGaits checks them against the set).
  Expected<std::vector<GaitWeight>> odd = ParseWeights("my gait=1");
  ASSERT_TRUE(odd.ok());
  EXPECT_EQ((*odd)[0].name, "my gait");
}

TEST(GaitBlendTest, RejectsUnknownAndRepeatedNames) {
  const GaitSet& set = ThreeGaits();
  Expected<PostureSeries> unknown = BlendGaits(set, std::vector<GaitWeight>{{"normal", 0.5}, {"tired", 0.5}});
  ASSERT_FALSE(unknown.ok());
  EXPECT_THAT(unknown.error(), HasSubstr("unknown gait 'tired'")) << unknown.error();
  EXPECT_THAT(unknown.error(), HasSubstr("normal, brisk, slow")) << unknown.error();
  Expected<PostureSeries> twice = BlendGaits(set, std::vector<GaitWeight>{{"brisk", 0.5}, {"brisk", 0.1}});
  ASSERT_FALSE(twice.ok());
  EXPECT_THAT(twice.error(), HasSubstr("'brisk'")) << twice.error();
  EXPECT_THAT(twice.error(), HasSubstr("twice")) << twice.error();
}

TEST(GaitBlendTest, RejectsWrongWeightCountsEmptySetsAndNonPositiveFrequencies) {
  const GaitSet& set = ThreeGaits();
  EXPECT_FALSE(BlendGaits(set, std::vector<double>{1.0, 0.0}).ok());
  EXPECT_FALSE(BlendGaits(set, std::vector<double>{1.0, 0.0, 0.0, 0.0}).ok());
  EXPECT_FALSE(BlendGaits(GaitSet{}, std::vector<double>{}).ok());
  EXPECT_FALSE(BlendGaits(GaitSet{}, std::vector<GaitWeight>{}).ok());
  // Extrapolating far from the fast gait towards the slow one: f = sum c_i f_i < 0.
  const double fb = set.gaits[1].frequency_hz, fs = set.gaits[2].frequency_hz;
  ASSERT_GT(fb, fs);
  // Weights (0, w, -w): coefficients w_i + (1 - 0) / 3, so f = f_avg + w (f_b - f_s).
  const double f_avg = (set.gaits[0].frequency_hz + fb + fs) / 3.0;
  const double w = -1.5 * f_avg / (fb - fs);
  Expected<PostureSeries> s = BlendGaits(set, std::vector<double>{0.0, w, -w});
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error(), HasSubstr("frequency")) << s.error();
  EXPECT_THAT(s.error(), HasSubstr("not a walk")) << s.error();
  // The other way, as far: f above any gait's (`check --weights happy=1e6` said "the reference
  // is shorter than two samples").
  const double up = (kMaxStrideFrequencyHz + 1.0 - f_avg) / (fb - fs);
  Expected<PostureSeries> fast = BlendGaits(set, std::vector<double>{0.0, up, -up});
  ASSERT_FALSE(fast.ok());
  EXPECT_THAT(fast.error(), HasSubstr("not a walk")) << fast.error();
  // Half as far, (f_avg + 6) / 2 Hz, is within the bound.
  ASSERT_LT(f_avg, 4.0);
  EXPECT_TRUE(BlendGaits(set, std::vector<double>{0.0, 0.5 * up, -0.5 * up}).ok());
}

TEST(GaitBlendTest, ZeroWeightsGiveTheAverageGait) {
  const GaitSet& set = ThreeGaits();
  const PostureSeries avg = Blend({0, 0, 0});
  double f = 0, v = 0;
  for (const GaitModel& g : set.gaits) {
    f += g.frequency_hz / 3.0;
    v += g.speed_mps / 3.0;
  }
  EXPECT_NEAR(avg.frequency_hz, f, 1e-12);
  EXPECT_NEAR(avg.speed_mps, v, 1e-12);
  EXPECT_EQ(avg.harmonics(), 3);  // the most any gait of the set has
  for (double p : Phases()) {
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(avg.dimension());
    for (const GaitModel& g : set.gaits) mean += g.Series().Evaluate(p) / 3.0;
    EXPECT_LT((avg.Evaluate(p) - mean).cwiseAbs().maxCoeff(), 1e-12) << p;
  }
  // Named weights: every gait not named weighs 0.
  Expected<PostureSeries> named = BlendGaits(set, std::vector<GaitWeight>{{"slow", 0.0}});
  ASSERT_TRUE(named.ok()) << named.error();
  EXPECT_LT(MaxDifference(*named, avg), 1e-12);
}

TEST(GaitBlendTest, OneHotWeightGivesThatGait) {
  const GaitSet& set = ThreeGaits();
  for (size_t i = 0; i < set.gaits.size(); ++i) {
    std::vector<double> w(set.gaits.size(), 0.0);
    w[i] = 1.0;
    const PostureSeries s = Blend(w);
    const PostureSeries g = set.gaits[i].Series();
    EXPECT_LT(MaxDifference(s, g), 1e-12) << set.gaits[i].name;
    EXPECT_NEAR(s.frequency_hz, g.frequency_hz, 1e-12);
    EXPECT_NEAR(s.speed_mps, g.speed_mps, 1e-12);
    Expected<PostureSeries> named = BlendGaits(set, std::vector<GaitWeight>{{set.gaits[i].name, 1.0}});
    ASSERT_TRUE(named.ok());
    EXPECT_LT(MaxDifference(*named, g), 1e-12);
  }
}

TEST(GaitBlendTest, ExtrapolationIsLinearInTheWeights) {
  for (const std::vector<double>& w :
       {std::vector<double>{0.7, 0.9, 0.0}, std::vector<double>{1.5, -0.4, 0.3}, std::vector<double>{-0.6, 0.0, 2.0}}) {
    std::vector<double> w2;
    for (double x : w) w2.push_back(2 * x);
    const PostureSeries b0 = Blend({0, 0, 0}), b1 = Blend(w), b2 = Blend(w2);
    for (double p : Phases()) {
      const Eigen::VectorXd step1 = b1.Evaluate(p) - b0.Evaluate(p);
      const Eigen::VectorXd step2 = b2.Evaluate(p) - b1.Evaluate(p);
      EXPECT_LT((step2 - step1).cwiseAbs().maxCoeff(), 1e-12) << p;
    }
    EXPECT_NEAR(b2.frequency_hz - b1.frequency_hz, b1.frequency_hz - b0.frequency_hz, 1e-12);
    EXPECT_NEAR(b2.speed_mps - b1.speed_mps, b1.speed_mps - b0.speed_mps, 1e-12);
  }
}

TEST(GaitBlendTest, FrequencyAndSpeedBlendByTheSameFormulaAndStrideLengthIsSpeedOverFrequency) {
  const GaitSet& set = ThreeGaits();
  const std::vector<double> w = {0.8, 0.6, -0.1};  // sum 1.3: extrapolates
  const PostureSeries s = Blend(w);
  double sum = 0, f_avg = 0, v_avg = 0, f = 0, v = 0, l = 0;
  for (size_t i = 0; i < 3; ++i) {
    sum += w[i];
    f_avg += set.gaits[i].frequency_hz / 3;
    v_avg += set.gaits[i].speed_mps / 3;
  }
  for (size_t i = 0; i < 3; ++i) {
    f += w[i] * set.gaits[i].frequency_hz;
    v += w[i] * set.gaits[i].speed_mps;
    l += w[i] * set.gaits[i].speed_mps / set.gaits[i].frequency_hz;
  }
  f += (1 - sum) * f_avg;
  v += (1 - sum) * v_avg;
  EXPECT_NEAR(s.frequency_hz, f, 1e-12);
  EXPECT_NEAR(s.speed_mps, v, 1e-12);
  EXPECT_NEAR(s.stride_length_m(), v / f, 1e-12);
  EXPECT_NEAR(s.period_s(), 1.0 / f, 1e-12);
  // The stride length is not blended on its own: here the two rules differ measurably.
  double l_avg = 0;
  for (const GaitModel& g : set.gaits) l_avg += g.speed_mps / g.frequency_hz / 3;
  l += (1 - sum) * l_avg;
  EXPECT_GT(std::abs(s.stride_length_m() - l), 1e-4);
}

TEST(GaitBlendTest, ABlendIsAGaitThatSamplesAndStaysAligned) {
  const GaitSet& set = ThreeGaits();
  for (const std::vector<double>& w : {std::vector<double>{0.5, 0.5, 0.0}, std::vector<double>{0.0, 0.3, 0.7}}) {
    const PostureSeries s = Blend(w);
    GaitSamplingOptions o;
    o.cycles = 2;
    Expected<motion::Motion> m = SampleGait(s, *set.space, o);
    ASSERT_TRUE(m.ok()) << m.error();
    EXPECT_EQ(m->clip.num_frames, static_cast<int>(std::lround(2 * s.period_s() * o.fps)));
    // Every gait has its left heel strike at phase 0, so an interpolating blend has it there
    // too (to within a few percent of a stride: the feet's timing blends, not exactly).
    Expected<HeelStrikes> h = FindHeelStrikes(s, *set.space);
    ASSERT_TRUE(h.ok()) << h.error();
    EXPECT_LT(PhaseDistance(h->left_phase, 0.0), 0.03) << h->left_phase;
  }
}

}  // namespace
}  // namespace gaitspace::gait
