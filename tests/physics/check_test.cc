// check.h: the calibration the default thresholds rest on (docs/calibration.md), kept as a
// test: every shared real clip is plausible; edits of them are implausible, each for the
// right reason; a strong extrapolation of a gait pair is implausible; and the same check twice
// gives bit-identical metrics.
#include "gaitspace/physics/check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "edits.h"
#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/physics/body_topology.h"
#include "physics_fixtures.h"
#include "rerig.h"
#include "test_paths.h"
#include "walks.h"

namespace gaitspace::physics {
namespace {

using ::testing::HasSubstr;

bool HasReason(const Verdict& v, const std::string& metric) {
  for (const std::string& r : v.reasons) {
    if (r.rfind(metric + " ", 0) == 0) return true;
  }
  return false;
}

std::string Reasons(const Verdict& v) {
  std::string s;
  for (const std::string& r : v.reasons) s += r + "; ";
  return s;
}

using testing::CheckClipOrDie;

// The four shared takes of each style fitted together, one gait per style, into *set.
void FitSharedStyles(const std::vector<std::string>& styles, gait::GaitFitOptions options, gait::GaitSet* set) {
  const std::vector<std::string> clips = gaitspace::testing::SharedClipPaths();
  ASSERT_EQ(clips.size(), 28u);
  for (const std::string& style : styles) {
    std::vector<motion::Motion> takes;
    for (const std::string& path : clips) {
      if (path.find("_" + style + "_") == std::string::npos) continue;
      Expected<motion::Motion> m = motion::ReadMotion(path);
      ASSERT_TRUE(m.ok()) << m.error();
      takes.push_back(std::move(m).value());
    }
    ASSERT_EQ(takes.size(), 4u) << style;
    std::vector<const motion::Motion*> ptrs;
    for (const motion::Motion& t : takes) ptrs.push_back(&t);
    options.name = style;
    options.space = set->space;
    Expected<gait::GaitModel> g = gait::FitGait(ptrs, options);
    ASSERT_TRUE(g.ok()) << g.error();
    ASSERT_TRUE(set->Add(std::move(g).value()).ok());
  }
}

TEST(CheckTest, OptionsAreValidatedPerPart) {
  CheckOptions o;
  EXPECT_TRUE(o.IsValid(nullptr));
  o.reference.cycles = 0;
  std::string e;
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_THAT(e, HasSubstr("cycles")) << e;
  o = CheckOptions{};
  o.inverse_dynamics.friction = 0;
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_THAT(e, HasSubstr("friction")) << e;
}

TEST(CheckTest, EverySharedRealClipIsPlausible) {
  const std::vector<std::string> clips = gaitspace::testing::SharedClipPaths();
  ASSERT_EQ(clips.size(), 28u);
  for (const std::string& path : clips) {
    Expected<motion::Motion> m = motion::ReadMotion(path);
    ASSERT_TRUE(m.ok()) << m.error();
    const CheckResult r = CheckClipOrDie(*m);
    EXPECT_TRUE(r.verdict.plausible()) << path << ": " << Reasons(r.verdict);
    EXPECT_EQ(r.tiers_run.size(), 2u);
  }
}

// Flight (notes/gait-events-and-contacts.md): a body off the floor that falls freely needs no
// contact force, so its frames are flight, not failures; the same body hovering at that height
// needs its whole weight, and every frame is airborne.
TEST(CheckTest, FreeFallIsFlightHoveringIsAirborne) {
  const motion::Motion walk = gaitspace::testing::Walk(motion::WalkStyle(), 4, 60);
  const testing::Built b = testing::BuildClipBodyOrDie(walk);
  ASSERT_TRUE(b.model);
  const Humanoid* h = &b.humanoid;
  const mjModel* model = b.model.get();
  Expected<Reference> r = ReferenceFromClip(*h, model, walk, {});
  ASSERT_TRUE(r.ok()) << r.error();
  // One pose, 0.3 s, the root 0.15 m up and thrown at 1.5 m/s (apex 0.26 m, back at 0.16 m).
  const double g = std::abs(model->opt.gravity[2]), v0 = 1.5;
  Reference fall = *r, hover = *r;
  const int n = static_cast<int>(0.3 / r->dt_s) + 1;
  for (Reference* x : {&fall, &hover}) {
    x->num_frames = n;
    x->qpos = r->qpos.col(0).replicate(1, n);
    x->qvel = Eigen::MatrixXd::Zero(r->qvel.rows(), n);
    x->qacc = Eigen::MatrixXd::Zero(r->qacc.rows(), n);
  }
  for (int t = 0; t < n; ++t) {
    const double s = t * r->dt_s;
    fall.qpos(2, t) += 0.15 + v0 * s - 0.5 * g * s * s;
    fall.qvel(2, t) = v0 - g * s;
    fall.qacc(2, t) = -g;
    hover.qpos(2, t) += 0.15;
  }
  CheckOptions o;
  Expected<CheckResult> falling = CheckReference(*h, model, fall, o);
  ASSERT_TRUE(falling.ok()) << falling.error();
  Expected<CheckResult> hovering = CheckReference(*h, model, hover, o);
  ASSERT_TRUE(hovering.ok()) << hovering.error();
  EXPECT_EQ(*falling->metrics.Get("flight_frac"), 1.0);
  EXPECT_EQ(*falling->metrics.Get("airborne_frac"), 0.0);
  EXPECT_LT(*falling->metrics.Get("id_residual_mean_bw"), 0.05);
  EXPECT_EQ(*hovering->metrics.Get("flight_frac"), 0.0);
  EXPECT_EQ(*hovering->metrics.Get("airborne_frac"), 1.0);
  EXPECT_TRUE(HasReason(hovering->verdict, "airborne_frac")) << Reasons(hovering->verdict);
  EXPECT_FALSE(HasReason(falling->verdict, "airborne_frac")) << Reasons(falling->verdict);
}

// The walker's jog and run (their centre of mass falls freely in flight) are plausible, and
// the run's flight frames need no force (free fall), so they count as flight, not as airborne
// failures; the jog's short flight keeps a sole within the contact band. The same runs raised
// 15 cm are implausible for the same reasons as a raised walk.
TEST(CheckTest, WalkerRunsArePlausibleTheirFlightIsFreeFall) {
  for (const std::string& name : motion::RunStyleNames()) {
    SCOPED_TRACE(name);
    const motion::WalkStyle style = *motion::WalkStyleByName(name);
    const motion::Motion run = gaitspace::testing::Walk(style, 6, 60);
    const CheckResult r = CheckClipOrDie(run);
    EXPECT_TRUE(r.verdict.plausible()) << Reasons(r.verdict);
    EXPECT_EQ(*r.metrics.Get("airborne_frac"), 0.0);
    if (name == "run") {
      EXPECT_GT(*r.metrics.Get("flight_frac"), 0.05);
    }
    std::printf("[ measured ] walker %s: residual %.3f bw (p95 %.2f), flight %.3f, airborne %.3f, skate %.3f m/m\n",
                name.c_str(), *r.metrics.Get("id_residual_mean_bw"), *r.metrics.Get("id_residual_p95_bw"),
                *r.metrics.Get("flight_frac"), *r.metrics.Get("airborne_frac"), *r.metrics.Get("skate_m_per_m"));
    const CheckResult raised = CheckClipOrDie(gaitspace::testing::RootRaised(run, 0.15));
    EXPECT_TRUE(HasReason(raised.verdict, "float_m")) << Reasons(raised.verdict);
    EXPECT_TRUE(HasReason(raised.verdict, "id_residual_mean_bw")) << Reasons(raised.verdict);
  }
}

// One authored cycle of the walker (`synth --cycles 1`: a seamless loop of one stride, played
// for the strides asked) is judged like the 4-stride walk it is one stride of, and so is the
// 4-stride walk held in place (travel from its planted feet).
TEST(CheckTest, TheWalkersOneCycleLoopAndInPlaceWalkJudgeLikeTheWalk) {
  const motion::WalkStyle style;
  const motion::Motion walk = gaitspace::testing::Walk(style, 4, 60);
  const CheckResult full = CheckClipOrDie(walk);
  ASSERT_TRUE(full.verdict.plausible()) << Reasons(full.verdict);
  const CheckResult loop = CheckClipOrDie(gaitspace::testing::Walk(style, 1, 60));
  const CheckResult still = CheckClipOrDie(gaitspace::testing::InPlace(walk));
  for (const CheckResult* r : {&loop, &still}) {
    EXPECT_TRUE(r->verdict.plausible()) << Reasons(r->verdict);
    EXPECT_NEAR(*r->metrics.Get("id_residual_mean_bw"), *full.metrics.Get("id_residual_mean_bw"), 0.02);
    EXPECT_NEAR(*r->metrics.Get("skate_m_per_m"), *full.metrics.Get("skate_m_per_m"), 0.03);
  }
  std::printf("[ measured ] walker: residual %.3f / loop %.3f / in place %.3f bw, skate %.3f / %.3f / %.3f m/m\n",
              *full.metrics.Get("id_residual_mean_bw"), *loop.metrics.Get("id_residual_mean_bw"),
              *still.metrics.Get("id_residual_mean_bw"), *full.metrics.Get("skate_m_per_m"),
              *loop.metrics.Get("skate_m_per_m"), *still.metrics.Get("skate_m_per_m"));
}

// A gait model of the walker's run is a run too when it keeps the root's motion: with 16
// principal components and harmonics 1..8 its flight is free fall and it is plausible. With the
// `fit` default (8 components, harmonics 1..3) the root's centimetre-scale bounce and surge are
// among the components left out (root position rms 3.2 mm against 1.0 mm), its flight needs
// 0.25 bw and it is implausible (printed, not asserted).
TEST(CheckTest, AGaitModelOfTheWalkerRunIsPlausibleWithEnoughComponents) {
  const motion::Motion run = gaitspace::testing::Walk(*motion::WalkStyleByName("run"), 6, 60);
  for (const auto& [components, harmonics] : {std::pair{16, 8}, std::pair{8, 3}}) {
    SCOPED_TRACE(std::to_string(components) + " components, harmonics 1.." + std::to_string(harmonics));
    gait::GaitFitOptions o;
    o.num_components = components;
    o.harmonics = harmonics;
    o.name = "run";
    const std::vector<const motion::Motion*> clips = {&run};
    Expected<gait::GaitModel> g = gait::FitGait(clips, o);
    ASSERT_TRUE(g.ok()) << g.error();
    EXPECT_NEAR(1.0 / g->frequency_hz, motion::StridePeriod(*motion::WalkStyleByName("run")), 0.005);
    EXPECT_NEAR(g->speed_mps, 3.2, 0.03);
    const testing::BuiltGait b = testing::BuildGaitOrDie(std::move(g).value());
    ASSERT_TRUE(b.body.model);
    Expected<CheckResult> r = CheckGait(b.body.humanoid, b.body.model.get(), b.series, *b.set.space, {});
    ASSERT_TRUE(r.ok()) << r.error();
    std::printf("[ measured ] walker run model, %d components, harmonics 1..%d: %s, residual %.3f bw, flight %.3f, "
                "airborne %.3f\n",
                components, harmonics, VerdictName(r->verdict.kind).data(), *r->metrics.Get("id_residual_mean_bw"),
                *r->metrics.Get("flight_frac"), *r->metrics.Get("airborne_frac"));
    if (components == 16) {
      EXPECT_TRUE(r->verdict.plausible()) << Reasons(r->verdict);
      EXPECT_GT(*r->metrics.Get("flight_frac"), 0.03);
    }
  }
}

// A take with its root travel removed (in place: the root moves frame by frame as the planted
// feet say, along and across the heading, since holding the root still drops the pelvis's sway
// too) and one stride of it made into an authored loop (a quarter-stride crossfade at its seam,
// played for the strides asked), against the take: one take of each dataset-2 style and two of
// dataset 1. The in-place version is judged like the take: plausible, its residual within
// 0.02 bw and its skate within 0.04 m/m of the take's (measured: +0.007 bw, +0.030 m/m at most).
// The loops are plausible: where strides differ most (exhausted_001, masculinity_002) the
// crossfade drags the planted foot by a few cm from where one stride put it to where the previous
// one did, within the slip a planted contact is allowed (inverse_dynamics.h; without it both
// were implausible on their residual's p95). The CMU take is left out: its one walk curves
// (28 deg over the segment), and neither a root held in place nor one stride looped keeps a curve
// (measured: take plausible 0.033 bw, in place 0.175, loop 0.166).
TEST(CheckTest, InPlaceAndLoopVersionsOfRealTakesAgainstTheTake) {
  const std::vector<std::string> clips = gaitspace::testing::SharedClipPaths();
  ASSERT_EQ(clips.size(), 28u);
  const double max_residual = *DefaultThresholds().Find("id_residual_mean_bw")->max;
  std::vector<std::string> paths;
  for (size_t i = 0; i < clips.size(); i += 4) paths.push_back(clips[i]);
  const std::vector<std::string> others = gaitspace::testing::BvhFilesIn(gaitspace::testing::SharedDataDir() +
                                                                          "/bandai-namco-walk-dataset-1");
  ASSERT_GE(others.size(), 14u);
  paths.push_back(others[0]);
  paths.push_back(others[7]);
  for (const std::string& path : paths) {
    SCOPED_TRACE(path);
    Expected<motion::Motion> m = motion::ReadMotion(path);
    ASSERT_TRUE(m.ok()) << m.error();
    const CheckResult take = CheckClipOrDie(*m);
    ASSERT_TRUE(take.verdict.plausible()) << Reasons(take.verdict);
    const CheckResult still = CheckClipOrDie(gaitspace::testing::InPlace(*m));
    EXPECT_TRUE(still.verdict.plausible()) << Reasons(still.verdict);
    EXPECT_LE(*still.metrics.Get("id_residual_mean_bw"), *take.metrics.Get("id_residual_mean_bw") + 0.02);
    EXPECT_NEAR(*still.metrics.Get("skate_m_per_m"), *take.metrics.Get("skate_m_per_m"), 0.04);
    Expected<gait::GaitCycles> c = gait::FindGaitCycles(*m);
    ASSERT_TRUE(c.ok()) << c.error();
    const int stride = static_cast<int>(std::lround(c->segment.period_s / m->clip.frame_time));
    const int first = c->segment.first_frame + c->segment.num_frames / 2 - stride / 2;
    const CheckResult loop = CheckClipOrDie(gaitspace::testing::AuthoredLoop(*m, first, stride, stride / 4));
    EXPECT_TRUE(loop.verdict.plausible()) << Reasons(loop.verdict);
    EXPECT_LE(*loop.metrics.Get("id_residual_mean_bw"), max_residual);
    std::printf("[ measured ] %s: skate take %.3f, in place %.3f, loop %.3f m/m; residual %.3f / %.3f / %.3f bw "
                "(p95 %.2f / %.2f / %.2f); verdicts %s / %s / %s\n",
                path.substr(path.rfind('/') + 1).c_str(), *take.metrics.Get("skate_m_per_m"),
                *still.metrics.Get("skate_m_per_m"), *loop.metrics.Get("skate_m_per_m"),
                *take.metrics.Get("id_residual_mean_bw"), *still.metrics.Get("id_residual_mean_bw"),
                *loop.metrics.Get("id_residual_mean_bw"), *take.metrics.Get("id_residual_p95_bw"),
                *still.metrics.Get("id_residual_p95_bw"), *loop.metrics.Get("id_residual_p95_bw"),
                VerdictName(take.verdict.kind).data(), VerdictName(still.verdict.kind).data(),
                VerdictName(loop.verdict.kind).data());
  }
}

// The shared CMU take bends its toes down through the floor at push-off (its toe boxes dug
// 7.9 cm in): both feet are fitted rigid, to the ball, and its soles stay above the penetration
// threshold. Its verdict is not asserted: its stance feet slide in the data (14 % of the
// reference's frames have every sole point within 2 cm of the floor moving more than 2 cm in
// 80 ms, the Bandai takes at most 0.6 %), which the kinetic-friction rule makes a residual
// (p95 0.46 bw against 0.3).
TEST(CheckTest, CmuTakeHasRigidSolesThatDoNotDig) {
  Expected<motion::Motion> m = motion::ReadMotion(gaitspace::testing::SharedDataDir() + "/cmu-142/142_03.bvh");
  ASSERT_TRUE(m.ok()) << m.error();
  const testing::Built b = testing::BuildClipBodyOrDie(*m);
  ASSERT_TRUE(b.model);
  for (const FootFit& foot : b.humanoid.feet) EXPECT_EQ(foot.boxes.size(), 1u);
  Expected<CheckResult> r = CheckClip(b.humanoid, b.model.get(), *m, {});
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_LE(*r->metrics.Get("penetration_m"), *DefaultThresholds().Find("penetration_m")->max);
  EXPECT_FALSE(HasReason(r->verdict, "penetration_m")) << Reasons(r->verdict);
  EXPECT_FALSE(HasReason(r->verdict, "airborne_frac")) << Reasons(r->verdict);
  std::printf("[ measured ] 142_03: penetration %.3f m, residual mean %.3f bw, p95 %.3f bw, verdict %s\n",
              *r->metrics.Get("penetration_m"), *r->metrics.Get("id_residual_mean_bw"),
              *r->metrics.Get("id_residual_p95_bw"), VerdictName(r->verdict.kind).data());
}

// One take per style, each edit failing on the metric that measures what the edit broke.
TEST(CheckTest, EditsOfRealClipsAreImplausibleForTheRightReason) {
  const std::vector<std::string> clips = gaitspace::testing::SharedClipPaths();
  ASSERT_EQ(clips.size(), 28u);
  for (size_t i = 0; i < clips.size(); i += 4) {
    SCOPED_TRACE(clips[i]);
    Expected<motion::Motion> m = motion::ReadMotion(clips[i]);
    ASSERT_TRUE(m.ok()) << m.error();
    const CheckResult fast = CheckClipOrDie(gaitspace::testing::TimeScaled(*m, 2.0));
    EXPECT_FALSE(fast.verdict.plausible());
    EXPECT_TRUE(HasReason(fast.verdict, "id_residual_mean_bw")) << Reasons(fast.verdict);
    const CheckResult raised = CheckClipOrDie(gaitspace::testing::RootRaised(*m, 0.15));
    EXPECT_TRUE(HasReason(raised.verdict, "float_m")) << Reasons(raised.verdict);
    EXPECT_TRUE(HasReason(raised.verdict, "id_residual_mean_bw")) << Reasons(raised.verdict);
    const CheckResult lowered = CheckClipOrDie(gaitspace::testing::RootRaised(*m, -0.10));
    EXPECT_TRUE(HasReason(lowered.verdict, "penetration_m")) << Reasons(lowered.verdict);
    const CheckResult travel = CheckClipOrDie(gaitspace::testing::RootTravelScaled(*m, 1.6));
    EXPECT_TRUE(HasReason(travel.verdict, "id_residual_mean_bw")) << Reasons(travel.verdict);
    // Neither is a gait any more (no steady steps: judged as a whole clip); both ask the
    // contacts for what they cannot give.
    Expected<gait::GaitCycles> c = gait::FindGaitCycles(*m);
    ASSERT_TRUE(c.ok()) << c.error();
    const int half_stride = static_cast<int>(std::lround(0.5 * c->segment.period_s / m->clip.frame_time));
    const CheckResult in_phase = CheckClipOrDie(gaitspace::testing::LegShifted(*m, half_stride));
    EXPECT_TRUE(HasReason(in_phase.verdict, "id_residual_mean_bw")) << Reasons(in_phase.verdict);
    const CheckResult frozen = CheckClipOrDie(gaitspace::testing::LegsFrozen(*m));
    EXPECT_TRUE(HasReason(frozen.verdict, "id_residual_mean_bw")) << Reasons(frozen.verdict);
    EXPECT_TRUE(frozen.gait_rule.starts_with("no gait")) << frozen.gait_rule;
  }
}

// normal + 2.5 x (active - normal), from the four takes of each style.
TEST(CheckTest, StrongExtrapolationOfAGaitPairIsImplausible) {
  gait::GaitSet set;
  ASSERT_NO_FATAL_FAILURE(FitSharedStyles({"normal", "active"}, gait::GaitFitOptions{}, &set));
  Expected<Humanoid> h = BuildSetHumanoid(set, {});
  ASSERT_TRUE(h.ok()) << h.error();
  Expected<MjModelPtr> m = LoadModel(*h);
  ASSERT_TRUE(m.ok()) << m.error();
  Expected<gait::PostureSeries> far = gait::BlendGaits(set, std::vector<double>{-1.5, 2.5});
  ASSERT_TRUE(far.ok()) << far.error();
  Expected<CheckResult> r = CheckGait(*h, m->get(), *far, *set.space, {});
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->verdict.kind, VerdictKind::kImplausible);
  EXPECT_TRUE(HasReason(r->verdict, "id_residual_mean_bw")) << Reasons(r->verdict);
}

// The shared styles fitted for physics (8 PCs, harmonics 1..3, the `fit` default; four takes
// each) judged with their feet cleaned: every input gait and every 50/50 pair of them is
// plausible, and a strong pair extrapolation (normal -1.75, other +2.75) is implausible for its
// residual. Measured (4 strides, sliding contacts, soles fitted in a typical flat-foot frame):
// inputs and pairs residual mean <= 0.06 bw; the extrapolations 0.121 (feminine), 0.207
// (exhausted), 0.50-3.9 (the others). At normal -1.5, other +2.5 feminine is plausible, on the
// bound (0.099 bw; the others 0.12-3.0). In the paper's form (4 PCs,
// sines 1,1,2,2) only elderly passes: its stance feet slide at 0.3-1.3 m/s (active), beyond
// what a clean-up within the legs' reach can hold (README, docs/calibration.md).
class GaitSetCalibration : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    set_ = new gait::GaitSet;
    gait::GaitFitOptions o;
    o.num_components = 8;
    o.harmonics = 3;
    ASSERT_NO_FATAL_FAILURE(FitSharedStyles(
        {"active", "elderly", "exhausted", "feminine", "masculine", "normal", "youthful"}, o, set_));
    Expected<Humanoid> h = BuildSetHumanoid(*set_, {});
    ASSERT_TRUE(h.ok()) << h.error();
    humanoid_ = new Humanoid(std::move(h).value());
    Expected<MjModelPtr> m = LoadModel(*humanoid_);
    ASSERT_TRUE(m.ok()) << m.error();
    model_ = new MjModelPtr(std::move(m).value());
  }
  static void TearDownTestSuite() {
    delete model_;
    delete humanoid_;
    delete set_;
  }
  static CheckResult Check(const std::string& weights) {
    Expected<std::vector<gait::GaitWeight>> w = gait::ParseWeights(weights);
    EXPECT_TRUE(w.ok()) << w.error();
    Expected<gait::PostureSeries> blend = gait::BlendGaits(*set_, *w);
    EXPECT_TRUE(blend.ok()) << blend.error();
    CheckOptions o;
    o.reference.cycles = 4;
    Expected<CheckResult> r = CheckGait(*humanoid_, model_->get(), *blend, *set_->space, o);
    EXPECT_TRUE(r.ok()) << r.error();
    if (r.ok()) {
      std::printf("[ gait set ] %-28s %-12s residual %.3f / %.3f bw, foot shift %.3f m, root drop %.3f m\n",
                  weights.c_str(), std::string(VerdictName(r->verdict.kind)).c_str(),
                  *r->metrics.Get("id_residual_mean_bw"), *r->metrics.Get("id_residual_p95_bw"),
                  *r->metrics.Get("cleanup_foot_shift_m"), *r->metrics.Get("cleanup_root_drop_m"));
    }
    return r.ok() ? std::move(r).value() : CheckResult{};
  }
  static inline gait::GaitSet* set_ = nullptr;
  static inline Humanoid* humanoid_ = nullptr;
  static inline MjModelPtr* model_ = nullptr;
};

TEST_F(GaitSetCalibration, EveryInputGaitAndEveryPairBlendIsPlausible) {
  ASSERT_NE(model_, nullptr);
  for (size_t i = 0; i < set_->gaits.size(); ++i) {
    const std::string a = set_->gaits[i].name;
    const CheckResult r = Check(a + "=1");
    EXPECT_TRUE(r.verdict.plausible()) << a << ": " << Reasons(r.verdict);
    for (size_t k = i + 1; k < set_->gaits.size(); ++k) {
      const std::string w = a + "=0.5," + set_->gaits[k].name + "=0.5";
      const CheckResult rb = Check(w);
      EXPECT_TRUE(rb.verdict.plausible()) << w << ": " << Reasons(rb.verdict);
    }
  }
}

TEST_F(GaitSetCalibration, StrongPairExtrapolationsAreImplausibleForTheirResidual) {
  ASSERT_NE(model_, nullptr);
  for (const gait::GaitModel& g : set_->gaits) {
    if (g.name == "normal") continue;
    // Feminine is the style closest to normal: 2.75x of their difference is plausible (residual
    // 0.048 / 0.094 bw since the fit stopped turning tired walkers' slow speed-ups into a surge
    // per stride); 4x is not.
    const double k = g.name == "feminine" ? 4.0 : 2.75;
    char buf[96];
    std::snprintf(buf, sizeof buf, "normal=%g,%s=%g", 1.0 - k, g.name.c_str(), k);
    const std::string w = buf;
    const CheckResult r = Check(w);
    EXPECT_EQ(r.verdict.kind, VerdictKind::kImplausible) << w;
    EXPECT_TRUE(HasReason(r.verdict, "id_residual_mean_bw")) << w << ": " << Reasons(r.verdict);
  }
}

// Other skeletons and frame rates, no retuning: the walker re-rigged CMU-style (31 joints, ZYX,
// 120 fps) and to 19 joints without toes (ZXY, 100 fps, metres, Z up) is plausible, and the
// same edits give it away. (A rigid toeless sole box once reached the toe tip and dug 4.6 cm
// into the floor at heel-off; it now ends at the ball of the foot: 0.55 cm.)
TEST(CheckTest, OtherRigsAndFrameRatesNeedNoRetuning) {
  for (const double fps : {120.0, 100.0}) {
    const motion::Motion walk = gaitspace::testing::Walk(motion::WalkStyle(), 5, fps);
    const motion::Motion rig = fps == 120.0 ? gaitspace::testing::CmuLikeRig(walk) : gaitspace::testing::NineteenJointRig(walk);
    SCOPED_TRACE(rig.skeleton.num_joints());
    const CheckResult r = CheckClipOrDie(rig);
    EXPECT_TRUE(r.verdict.plausible()) << Reasons(r.verdict);
    EXPECT_LT(*r.metrics.Get("penetration_m"), 0.02);
    EXPECT_LT(*r.metrics.Get("id_residual_mean_bw"), 0.1);
    EXPECT_TRUE(HasReason(CheckClipOrDie(gaitspace::testing::RootRaised(rig, 0.15)).verdict, "float_m"));
    EXPECT_TRUE(HasReason(CheckClipOrDie(gaitspace::testing::TimeScaled(rig, 2.0)).verdict, "id_residual_mean_bw"));
  }
}

// Feet that end at the ankle (a zero-length End Site, no foot bone): the knees give the forward
// direction, each sole is one rigid box from the heel to the ball, and the walk is plausible,
// fitted or not; raised, it is not.
TEST(CheckTest, FeetEndingAtTheAnkleAreFeet) {
  const motion::Motion walk = gaitspace::testing::Walk(motion::WalkStyle(), 4, 60);
  motion::Motion rig = gaitspace::testing::PruneToEndSite(walk, "LeftToeBase", 0.0);
  rig = gaitspace::testing::PruneToEndSite(rig, "RightToeBase", 0.0);
  const testing::Built b = testing::BuildClipBodyOrDie(rig);
  ASSERT_TRUE(b.model);
  for (const FootFit& foot : b.humanoid.feet) EXPECT_EQ(foot.boxes.size(), 1u);
  Expected<BodyTopology> t = ClassifyBody(rig);
  ASSERT_TRUE(t.ok()) << t.error();
  EXPECT_GT(t->forward_W.dot(Eigen::Vector3d(0, -1, 0)), 0.99);  // the walker walks along world -Y
  Expected<CheckResult> r = CheckClip(b.humanoid, b.model.get(), rig, {});
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r->verdict.plausible()) << Reasons(r->verdict);
  EXPECT_TRUE(HasReason(CheckClipOrDie(gaitspace::testing::RootRaised(rig, 0.15)).verdict, "float_m"));
  gait::GaitFitOptions o;
  o.name = "ankle";
  o.num_components = 8;
  o.harmonics = 3;
  Expected<gait::GaitModel> g = gait::FitGait(rig, o);
  ASSERT_TRUE(g.ok()) << g.error();
  const testing::BuiltGait fitted = testing::BuildGaitOrDie(std::move(g).value());
  ASSERT_TRUE(fitted.body.model);
  Expected<CheckResult> rg = CheckGait(fitted.body.humanoid, fitted.body.model.get(), fitted.series, *fitted.set.space, {});
  ASSERT_TRUE(rg.ok()) << rg.error();
  EXPECT_TRUE(rg->verdict.plausible()) << Reasons(rg->verdict);
}

// A blend that evaluates to NaN is reported as unstable with the reason, not judged or crashed.
TEST(CheckTest, NonFiniteReferenceIsUnstable) {
  const motion::Motion walk = gaitspace::testing::Walk(motion::WalkStyle(), 4, 30);
  gait::GaitFitOptions o;
  o.name = "normal";
  Expected<gait::GaitModel> g = gait::FitGait(walk, o);
  ASSERT_TRUE(g.ok()) << g.error();
  gait::GaitSet set;
  ASSERT_TRUE(set.Add(*g).ok());
  Expected<Humanoid> h = BuildSetHumanoid(set, {});
  ASSERT_TRUE(h.ok()) << h.error();
  Expected<MjModelPtr> m = LoadModel(*h);
  ASSERT_TRUE(m.ok()) << m.error();
  gait::PostureSeries broken = g->Series();
  broken.constant[5] = std::nan("");
  CheckOptions co;
  co.reference.cycles = 1;
  Expected<CheckResult> r = CheckGait(*h, m->get(), broken, *set.space, co);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->verdict.kind, VerdictKind::kUnstable);
  ASSERT_EQ(r->verdict.reasons.size(), 1u);
  EXPECT_THAT(r->verdict.reasons[0], HasSubstr("not finite")) << r->verdict.reasons[0];
}

TEST(CheckTest, TheSameCheckTwiceIsBitIdentical) {
  const std::vector<std::string> clips = gaitspace::testing::SharedClipPaths();
  ASSERT_FALSE(clips.empty());
  Expected<motion::Motion> m = motion::ReadMotion(clips.front());
  ASSERT_TRUE(m.ok()) << m.error();
  const CheckResult a = CheckClipOrDie(*m), b = CheckClipOrDie(*m);
  const auto va = a.metrics.Values(), vb = b.metrics.Values();
  ASSERT_EQ(va.size(), vb.size());
  for (size_t i = 0; i < va.size(); ++i) {
    EXPECT_EQ(va[i].first, vb[i].first);
    EXPECT_EQ(std::memcmp(&va[i].second, &vb[i].second, sizeof(double)), 0) << va[i].first;
  }
}

}  // namespace
}  // namespace gaitspace::physics
