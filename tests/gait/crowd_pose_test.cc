// Crowd pose evaluation (crowd_pose.h): every invalid input first, then the float evaluator
// against the double reference (BlendGaits + PostureSeries::Evaluate + RotationExp + reference):
// within 1e-5 rad per rotation (sign-insensitive: the angle of q_ref^-1 q) and 1e-5 m for the
// root, on the procedural walker's five styles, a rig with channel angles and rotations beyond
// the polynomials' range, and the real shared clips; then determinism. That the cost does not
// depend on the number of gaits is the benchmark's business (bench/crowd_bench.cc).
#include "gaitspace/gait/crowd_pose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/motion/procedural_walker.h"
#include "non_finite.h"
#include "synthetic_gaits.h"
#include "test_paths.h"
#include "walks.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

// The walker's five styles fitted (paper form) in one posture space.
const GaitSet& WalkerSet() {
  static const GaitSet* set = [] {
    auto* s = new GaitSet;
    for (const std::string& name : motion::WalkStyleNames()) {
      const motion::Motion walk = testing::Walk(*motion::WalkStyleByName(name), 4, 30);
      GaitFitOptions fo;
      fo.name = name;
      fo.space = s->space;
      Expected<GaitModel> g = FitGait(walk, fo);
      EXPECT_TRUE(g.ok()) << g.error();
      EXPECT_TRUE(s->Add(std::move(g).value()).ok());
    }
    return s;
  }();
  return *set;
}

// Every kernel this CPU can run.
std::vector<CrowdPoseKernel> Kernels() {
  std::vector<CrowdPoseKernel> out;
  for (CrowdPoseKernel k : {CrowdPoseKernel::kBaseline, CrowdPoseKernel::kAvx2, CrowdPoseKernel::kAvx512}) {
    if (CrowdPoseEvaluator::Supports(k)) out.push_back(k);
  }
  return out;
}

std::string Label(const char* what, CrowdPoseKernel k) {
  return std::string(what) + " [" + CrowdPoseEvaluator::KernelName(k) + "]";
}

struct Outputs {
  std::vector<float> rotations, positions, angles;
  Outputs(const CrowdPoseEvaluator& e)
      : rotations(static_cast<size_t>(e.num_characters()) * e.num_rotations() * 4, -7.0f),
        positions(static_cast<size_t>(e.num_characters()) * 3, -7.0f),
        angles(static_cast<size_t>(e.num_characters()) * e.num_angles(), -7.0f) {}
  CrowdPoseOutput view() { return {rotations, positions, angles}; }
};

// Angle of q_ref^-1 q (q need not be unit), sign-insensitive.
double QuaternionAngle(const Eigen::Quaterniond& ref, const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond d = ref.conjugate() * q.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

struct Errors {
  double rotation_rad = 0, unit_norm = 0, position_m = 0, angle_rad = 0;
  int beyond_pi = 0;  // reference rotations with |v| > pi (the exact fallback)
  int checked = 0;    // poses compared
};

// Compares character c of the evaluator (weights w, phase) with the double reference.
void Compare(const GaitSet& set, const CrowdPoseEvaluator& e, int c, const std::vector<double>& w, double phase,
             const Outputs& out, Errors* err, bool check_position = true) {
  Expected<PostureSeries> blend = BlendGaits(set, w);
  ASSERT_TRUE(blend.ok()) << blend.error();
  const Eigen::VectorXd p = blend->Evaluate(phase);
  const PostureSpace& space = *set.space;
  int r = 0, a = 0;
  for (const PostureBlock& b : space.blocks()) {
    switch (b.kind) {
      case PostureBlock::Kind::kRootPosition: {
        const double x = p[b.column + 1] + blend->speed_mps / blend->frequency_hz * phase;
        const Eigen::Vector3d ref(x, p[b.column + 2], p[b.column]);
        const float* got = &out.positions[static_cast<size_t>(c) * 3];
        const Eigen::Vector3d q(got[0], got[1], got[2]);
        if (check_position) {
          err->position_m = std::max(err->position_m, (q - ref).cwiseAbs().maxCoeff());
        } else {
          // Far along the walk: float resolution of x (relative 6e-8) is all that is left.
          err->position_m = std::max(err->position_m, std::abs(q.y() - ref.y()));
          err->position_m = std::max(err->position_m, std::abs(q.z() - ref.z()));
          EXPECT_NEAR(q.x(), ref.x(), 1e-7 * std::abs(ref.x()) + 1e-5);
        }
        break;
      }
      case PostureBlock::Kind::kRootOrientation:
      case PostureBlock::Kind::kJointRotation: {
        const Eigen::Vector3d v = p.segment<3>(b.column);
        if (v.norm() > std::numbers::pi) ++err->beyond_pi;
        const Eigen::Quaterniond ref(space.reference(b.joint) * RotationExp(v));
        EXPECT_EQ(e.rotation_joints()[static_cast<size_t>(r)], b.joint);
        const float* got = &out.rotations[(static_cast<size_t>(c) * e.num_rotations() + r) * 4];
        const Eigen::Quaterniond q(got[0], got[1], got[2], got[3]);
        err->rotation_rad = std::max(err->rotation_rad, QuaternionAngle(ref, q));
        err->unit_norm = std::max(err->unit_norm, std::abs(q.norm() - 1.0));
        ++r;
        break;
      }
      case PostureBlock::Kind::kChannelAngle: {
        EXPECT_EQ(e.angle_channels()[static_cast<size_t>(a)], b.channel);
        const float got = out.angles[static_cast<size_t>(c) * e.num_angles() + a];
        err->angle_rad = std::max(err->angle_rad, std::abs(got - p[b.column]));
        ++a;
        break;
      }
    }
  }
  EXPECT_EQ(r, e.num_rotations());
  EXPECT_EQ(a, e.num_angles());
  ++err->checked;
}

// Evaluates the crowd once at `phases` and compares every character with the double reference
// of its weights (weights[c]), into *err.
void EvaluateAndCompare(const GaitSet& set, CrowdPoseEvaluator& e, const std::vector<std::vector<double>>& weights,
                        const std::vector<double>& phases, Errors* err, bool check_position = true) {
  Outputs out(e);
  ASSERT_TRUE(e.Evaluate(phases, out.view()).ok());
  for (size_t c = 0; c < phases.size(); ++c) {
    Compare(set, e, static_cast<int>(c), weights[c], phases[c], out, err, check_position);
  }
}

void ExpectWithinTolerance(const Errors& err, const std::string& label) {
  const char* what = label.c_str();
  std::printf("[ crowd    ] %s: %d poses, max rotation error %.3g rad, |q| - 1 %.3g, root %.3g m, angles %.3g rad, "
              "%d rotations beyond pi\n",
              what, err.checked, err.rotation_rad, err.unit_norm, err.position_m, err.angle_rad, err.beyond_pi);
  EXPECT_LT(err.rotation_rad, 1e-5) << what;
  EXPECT_LT(err.unit_norm, 1e-5) << what;
  EXPECT_LT(err.position_m, 1e-5) << what;
  EXPECT_LT(err.angle_rad, 1e-5) << what;
}

// How a pass places the characters' series: as the caller set them (each its own), every other
// character (even ones) on a shared series of its weights, or all of them shared.
enum class Sharing { kOwn, kEveryOther, kAll };
constexpr Sharing kSharings[] = {Sharing::kOwn, Sharing::kEveryOther, Sharing::kAll};
const char* SharingName(Sharing s) { return s == Sharing::kOwn ? "own" : s == Sharing::kEveryOther ? "half shared" : "shared"; }

// Moves characters onto shared series of their weights[c] (one each) or back onto their own,
// as `sharing` says.
void Share(CrowdPoseEvaluator* e, const std::vector<std::vector<double>>& weights, Sharing sharing) {
  for (int c = 0; c < static_cast<int>(weights.size()); ++c) {
    const bool shared = sharing == Sharing::kAll || (sharing == Sharing::kEveryOther && c % 2 == 0);
    if (!shared) {
      ASSERT_TRUE(e->SetWeights(c, weights[static_cast<size_t>(c)]).ok());
      ASSERT_EQ(e->shared_of(c), -1);
      continue;
    }
    Expected<int> t = e->AddSharedWeights(weights[static_cast<size_t>(c)]);
    ASSERT_TRUE(t.ok()) << t.error();
    ASSERT_TRUE(e->UseShared(c, *t).ok());
    ASSERT_EQ(e->shared_of(c), *t);
  }
}

// Every sharing in turn (own, half and all characters on shared series) with every kernel:
// the crowd evaluated once and compared with the double reference (within tolerance); returns
// the fewest reference rotations beyond pi any pass met.
int ExpectEveryKernelMatches(const GaitSet& set, CrowdPoseEvaluator* e, const std::vector<std::vector<double>>& weights,
                             const std::vector<double>& phases, const char* what) {
  int beyond_pi = std::numeric_limits<int>::max();
  for (Sharing sharing : kSharings) {
    Share(e, weights, sharing);
    for (CrowdPoseKernel kernel : Kernels()) {
      EXPECT_TRUE(e->SetKernel(kernel).ok());
      Errors err;
      EvaluateAndCompare(set, *e, weights, phases, &err);
      ExpectWithinTolerance(err, Label((std::string(what) + ", " + SharingName(sharing)).c_str(), kernel));
      beyond_pi = std::min(beyond_pi, err.beyond_pi);
    }
  }
  return beyond_pi;
}

// ---------------------------------------------------------------------------- invalid inputs

TEST(CrowdPoseTest, CreateRejectsBadCrowdSizesAndSets) {
  const GaitSet& set = WalkerSet();
  EXPECT_FALSE(CrowdPoseEvaluator::Create(set, 0).ok());
  EXPECT_FALSE(CrowdPoseEvaluator::Create(set, -3).ok());
  EXPECT_FALSE(CrowdPoseEvaluator::Create(set, CrowdPoseEvaluator::kMaxCharacters + 1).ok());
  EXPECT_FALSE(CrowdPoseEvaluator::Create(GaitSet{}, 10).ok());
  GaitSet no_space = set;
  no_space.space = nullptr;
  EXPECT_FALSE(CrowdPoseEvaluator::Create(no_space, 10).ok());
  GaitSet short_mean = set;
  short_mean.gaits[1].mean.conservativeResize(short_mean.gaits[1].mean.size() - 1);
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(short_mean, 10);
  ASSERT_FALSE(e.ok());
  EXPECT_THAT(e.error(), HasSubstr("brisk")) << e.error();
  GaitSet bad_harmonic = set;
  bad_harmonic.gaits[0].components[0].harmonics[0] = 0;
  EXPECT_FALSE(CrowdPoseEvaluator::Create(bad_harmonic, 10).ok());
  GaitSet nan_mean = set;
  nan_mean.gaits[2].mean[4] = kNaN;
  EXPECT_FALSE(CrowdPoseEvaluator::Create(nan_mean, 10).ok());
  EXPECT_TRUE(CrowdPoseEvaluator::Create(set, 1).ok());
}

TEST(CrowdPoseTest, SetWeightsRejectsBadCharactersAndWeightsAndKeepsTheOldSeries) {
  const GaitSet& set = WalkerSet();
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(set, 20);
  ASSERT_TRUE(e.ok()) << e.error();
  ASSERT_EQ(e->num_gaits(), 5);
  const std::vector<double> good = {0.5, 0.0, 0.0, 0.5, 0.0};
  ASSERT_TRUE(e->SetWeights(3, good).ok());
  const std::vector<double> phases(20, 0.3);
  Outputs before(*e);
  ASSERT_TRUE(e->Evaluate(phases, before.view()).ok());

  EXPECT_FALSE(e->SetWeights(-1, good).ok());
  EXPECT_FALSE(e->SetWeights(20, good).ok());
  EXPECT_FALSE(e->SetWeights(3, std::vector<double>{0.5, 0.5}).ok());
  EXPECT_FALSE(e->SetWeights(3, std::vector<double>(6, 0.1)).ok());
  EXPECT_FALSE(e->SetWeights(3, std::vector<double>{}).ok());
  Status nan = e->SetWeights(3, std::vector<double>{0.5, kNaN, 0, 0, 0});
  ASSERT_FALSE(nan.ok());
  EXPECT_THAT(nan.error(), HasSubstr("brisk")) << nan.error();
  EXPECT_FALSE(e->SetWeights(3, std::vector<double>{kInf, 0, 0, 0, 0}).ok());
  // slow = 4, brisk = -3: the stride frequency turns negative.
  std::vector<double> backwards(5, 0.0);
  backwards[static_cast<size_t>(set.Find("slow"))] = 4;
  backwards[static_cast<size_t>(set.Find("brisk"))] = -3;
  ASSERT_FALSE(BlendGaits(set, backwards).ok());
  EXPECT_FALSE(e->SetWeights(3, backwards).ok());

  Outputs after(*e);
  ASSERT_TRUE(e->Evaluate(phases, after.view()).ok());
  EXPECT_EQ(after.rotations, before.rotations);
  EXPECT_EQ(after.positions, before.positions);
}

TEST(CrowdPoseTest, SetSeriesRejectsSeriesOfAnotherShape) {
  const GaitSet& set = WalkerSet();
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(set, 4);
  ASSERT_TRUE(e.ok()) << e.error();
  const PostureSeries good = *BlendGaits(set, std::vector<double>(5, 0.2));
  EXPECT_TRUE(e->SetSeries(0, good).ok());
  EXPECT_FALSE(e->SetSeries(4, good).ok());
  EXPECT_FALSE(e->SetSeries(-1, good).ok());
  PostureSeries s = good;
  s.constant.conservativeResize(s.dimension() - 1);
  EXPECT_FALSE(e->SetSeries(0, s).ok());
  EXPECT_FALSE(e->SetSeries(0, good.WithHarmonics(e->harmonics() + 1)).ok());
  s = good;
  s.sine(3, 1) = kNaN;
  EXPECT_FALSE(e->SetSeries(0, s).ok());
  s = good;
  s.frequency_hz = 0;
  EXPECT_FALSE(e->SetSeries(0, s).ok());
  s.frequency_hz = kInf;
  EXPECT_FALSE(e->SetSeries(0, s).ok());
  s = good;
  s.speed_mps = kNaN;
  EXPECT_FALSE(e->SetSeries(0, s).ok());
}

TEST(CrowdPoseTest, SharedSeriesRejectBadWeightsSeriesAndIndices) {
  const GaitSet& set = WalkerSet();
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(set, 6);
  ASSERT_TRUE(e.ok()) << e.error();
  EXPECT_EQ(e->num_shared(), 1);  // the average gait, everyone's at the start
  for (int c = 0; c < 6; ++c) EXPECT_EQ(e->shared_of(c), 0);
  EXPECT_FALSE(e->AddSharedWeights(std::vector<double>{0.5, 0.5}).ok());
  Expected<int> nan = e->AddSharedWeights(std::vector<double>{0.5, kNaN, 0, 0, 0});
  ASSERT_FALSE(nan.ok());
  EXPECT_THAT(nan.error(), HasSubstr("brisk")) << nan.error();
  std::vector<double> backwards(5, 0.0);
  backwards[static_cast<size_t>(set.Find("slow"))] = 4;
  backwards[static_cast<size_t>(set.Find("brisk"))] = -3;
  EXPECT_FALSE(e->AddSharedWeights(backwards).ok());
  PostureSeries s = *BlendGaits(set, std::vector<double>(5, 0.2));
  s.frequency_hz = 0;
  EXPECT_FALSE(e->AddSharedSeries(s).ok());
  EXPECT_FALSE(e->AddSharedSeries(s.WithHarmonics(e->harmonics() + 1)).ok());
  EXPECT_EQ(e->num_shared(), 1);  // nothing added by the failures

  Expected<int> t = e->AddSharedWeights(std::vector<double>{0.5, 0.0, 0.0, 0.5, 0.0});
  ASSERT_TRUE(t.ok()) << t.error();
  EXPECT_EQ(*t, 1);
  Status bad_shared = e->UseShared(2, 2);
  ASSERT_FALSE(bad_shared.ok());
  EXPECT_THAT(bad_shared.error(), HasSubstr("shared series 2")) << bad_shared.error();
  EXPECT_FALSE(e->UseShared(2, -1).ok());
  EXPECT_FALSE(e->UseShared(6, 1).ok());
  EXPECT_FALSE(e->UseShared(-1, 1).ok());
  EXPECT_EQ(e->shared_of(2), 0);
  ASSERT_TRUE(e->UseShared(2, 1).ok());
  EXPECT_EQ(e->shared_of(2), 1);
  EXPECT_DOUBLE_EQ(e->frequency_hz(2), BlendGaits(set, std::vector<double>{0.5, 0.0, 0.0, 0.5, 0.0})->frequency_hz);
}

TEST(CrowdPoseTest, EvaluateRejectsArraysOfTheWrongSizeAndWritesNothing) {
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(WalkerSet(), 5);
  ASSERT_TRUE(e.ok()) << e.error();
  Outputs out(*e);
  const std::vector<double> phases(5, 0.25);
  EXPECT_TRUE(e->Validate(phases, out.view()).ok());
  EXPECT_FALSE(e->Validate(std::vector<double>(4, 0.0), out.view()).ok());
  EXPECT_FALSE(e->Evaluate(std::vector<double>(6, 0.0), out.view()).ok());
  EXPECT_FALSE(e->Evaluate({}, out.view()).ok());
  CrowdPoseOutput v = out.view();
  v.rotations = v.rotations.first(v.rotations.size() - 1);
  Status st = e->Evaluate(phases, v);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error(), HasSubstr("rotations")) << st.error();
  v = out.view();
  v.root_positions = v.root_positions.first(14);
  EXPECT_FALSE(e->Evaluate(phases, v).ok());
  v = out.view();
  v.rotations = {};
  EXPECT_FALSE(e->Evaluate(phases, v).ok());
  std::vector<float> extra(1);
  v = out.view();
  v.angles = extra;  // the walker has no channel angles
  EXPECT_FALSE(e->Evaluate(phases, v).ok());
  for (float x : out.rotations) ASSERT_EQ(x, -7.0f);
  for (float x : out.positions) ASSERT_EQ(x, -7.0f);
  EXPECT_TRUE(e->Evaluate(phases, out.view()).ok());
}

// ---------------------------------------------------------------------------- numbers

TEST(CrowdPoseTest, LayoutFollowsThePostureSpace) {
  const GaitSet& set = WalkerSet();
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(set, 3);
  ASSERT_TRUE(e.ok()) << e.error();
  EXPECT_EQ(e->num_characters(), 3);
  EXPECT_EQ(e->dimension(), set.space->dimension());
  EXPECT_EQ(e->harmonics(), 2);  // paper form
  EXPECT_EQ(e->num_angles(), 0);
  EXPECT_EQ(e->rotation_joints().front(), set.space->body_root());
  EXPECT_EQ(3 + 3 * e->num_rotations(), set.space->dimension());
}

TEST(CrowdPoseTest, MatchesTheDoubleReferenceOnTheWalkerIncludingExtrapolation) {
  const GaitSet& set = WalkerSet();
  const int n = 37;  // two full blocks and a partial one
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(set, n);
  ASSERT_TRUE(e.ok()) << e.error();
  std::mt19937 engine(11);
  std::uniform_real_distribution<double> uw(-0.5, 1.5), up(-3.0, 3.0);
  std::vector<std::vector<double>> weights;
  for (int g = 0; g < 5; ++g) {
    std::vector<double> one_hot(5, 0.0);
    one_hot[static_cast<size_t>(g)] = 1.0;
    weights.push_back(one_hot);
    one_hot[static_cast<size_t>(g)] = 2.5;
    weights.push_back(one_hot);
    one_hot[static_cast<size_t>(g)] = -1.0;
    weights.push_back(one_hot);
  }
  weights.push_back(std::vector<double>(5, 0.0));  // the average gait
  weights.push_back({2.5, 0, -1, 0, 0});
  weights.push_back({-1, 2.5, 0, 2.5, -1});
  while (static_cast<int>(weights.size()) < n) {
    std::vector<double> w(5);
    for (double& x : w) x = uw(engine);
    weights.push_back(w);
  }
  std::vector<double> phases(static_cast<size_t>(n));
  for (int c = 0; c < n; ++c) {
    ASSERT_TRUE(e->SetWeights(c, weights[static_cast<size_t>(c)]).ok());
    EXPECT_NEAR(e->frequency_hz(c), BlendGaits(set, weights[static_cast<size_t>(c)])->frequency_hz, 1e-12);
    phases[static_cast<size_t>(c)] = up(engine);
  }
  phases[0] = 0.0;
  phases[1] = 0.125;  // quadrant boundaries of the phase reduction
  phases[2] = -0.375;
  phases[3] = 0.5;
  phases[4] = 1.0 - 1e-12;
  for (Sharing sharing : kSharings) {
    Share(&*e, weights, sharing);
    for (CrowdPoseKernel kernel : Kernels()) {
      ASSERT_TRUE(e->SetKernel(kernel).ok());
      std::vector<double> p = phases;
      Errors err;
      for (int step = 0; step < 8; ++step) {
        EvaluateAndCompare(set, *e, weights, p, &err);
        e->AdvancePhases(0.1, p);
      }
      ExpectWithinTolerance(err, Label((std::string("walker, 5 gaits, weights -1..2.5, ") + SharingName(sharing)).c_str(), kernel));
    }
  }
}

TEST(CrowdPoseTest, FarAlongTheWalkRotationsStayExact) {
  // The phase is reduced in double: 10^5 strides on, rotations are as accurate as at phase 0;
  // the root's x is float (relative 6e-8).
  const GaitSet& set = WalkerSet();
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(set, 16);
  ASSERT_TRUE(e.ok()) << e.error();
  std::vector<double> phases;
  for (int c = 0; c < 16; ++c) phases.push_back((c % 2 ? -1.0 : 1.0) * (1e5 + 0.37 * c));
  const std::vector<std::vector<double>> average(16, std::vector<double>(5, 0.0));
  for (Sharing sharing : kSharings) {
    Share(&*e, average, sharing);
    for (CrowdPoseKernel kernel : Kernels()) {
      ASSERT_TRUE(e->SetKernel(kernel).ok());
      Errors err;
      EvaluateAndCompare(set, *e, average, phases, &err, false);
      ExpectWithinTolerance(err, Label((std::string("walker, phases +-1e5 strides, ") + SharingName(sharing)).c_str(), kernel));
    }
  }
}

TEST(CrowdPoseTest, ChannelAnglesHarmonicsAndRotationsBeyondPi) {
  // 3 harmonics (a compiled-in kernel) and 6 (the generic one).
  for (int harmonics : {3, 6}) {
    const GaitSet set = testing::SyntheticGaitSet(harmonics, 5u + static_cast<unsigned>(harmonics));
    const int n = 50;
    Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(set, n);
    ASSERT_TRUE(e.ok()) << e.error();
    EXPECT_EQ(e->harmonics(), harmonics);
    EXPECT_EQ(e->num_rotations(), 3);  // Root, Spine, Wrist
    EXPECT_EQ(e->num_angles(), 3);     // Knee X, Elbow Z and Y
    std::mt19937 engine(3);
    std::uniform_real_distribution<double> uw(-1.0, 2.5), up(0.0, 2.0);
    std::vector<std::vector<double>> weights;
    std::vector<double> phases;
    for (int c = 0; c < n; ++c) {
      std::vector<double> w = {uw(engine), uw(engine), uw(engine)};
      // The synthetic gaits' frequencies 0.9, 1.0, 1.1 blend to f > 0 for these weights.
      ASSERT_TRUE(e->SetWeights(c, w).ok());
      weights.push_back(w);
      phases.push_back(up(engine));
    }
    const int beyond_pi = ExpectEveryKernelMatches(set, &*e, weights, phases,
                                                   harmonics == 3 ? "synthetic rig, H = 3" : "synthetic rig, H = 6");
    EXPECT_GT(beyond_pi, 0) << "the exact fallback was not exercised";
  }
}

TEST(CrowdPoseTest, ExpMapHoldsForAnyAngle) {
  // Constant series whose rotation vectors have |v| from 0 through the polynomials' limit pi to
  // many turns (reduced by 2 pi k), on random axes, one per rotation block.
  const GaitSet& set = WalkerSet();
  const std::vector<double> angles = {0.0, 1e-6, 1e-3, 0.5, 1.8, 3.0, std::numbers::pi - 1e-6, std::numbers::pi + 1e-6,
                                      4.0, 2 * std::numbers::pi, 7.0, 3 * std::numbers::pi, 12.0, 30.0, 100.0};
  const int n = static_cast<int>(angles.size());
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(set, n);
  ASSERT_TRUE(e.ok()) << e.error();
  std::mt19937 engine(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<PostureSeries> series;
  for (int c = 0; c < n; ++c) {
    PostureSeries s = *BlendGaits(set, std::vector<double>(5, 0.0));
    s.sine.setZero();
    s.cosine.setZero();
    for (const PostureBlock& b : set.space->blocks()) {
      if (b.kind == PostureBlock::Kind::kRootOrientation || b.kind == PostureBlock::Kind::kJointRotation) {
        s.constant.segment<3>(b.column) = angles[static_cast<size_t>(c)] *
                                          Eigen::Vector3d(u(engine), u(engine), u(engine)).normalized();
      }
    }
    ASSERT_TRUE(e->SetSeries(c, s).ok());
    series.push_back(s);
  }
  const std::vector<double> phases(static_cast<size_t>(n), 0.3);
  for (CrowdPoseKernel kernel : Kernels()) {
    ASSERT_TRUE(e->SetKernel(kernel).ok());
    Outputs out(*e);
    ASSERT_TRUE(e->Evaluate(phases, out.view()).ok());
    for (int c = 0; c < n; ++c) {
      const Eigen::VectorXd p = series[static_cast<size_t>(c)].Evaluate(0.3);
      int r = 0;
      double worst = 0;
      for (const PostureBlock& b : set.space->blocks()) {
        if (b.kind != PostureBlock::Kind::kRootOrientation && b.kind != PostureBlock::Kind::kJointRotation) continue;
        const Eigen::Quaterniond ref(set.space->reference(b.joint) * RotationExp(p.segment<3>(b.column)));
        const float* got = &out.rotations[(static_cast<size_t>(c) * e->num_rotations() + r++) * 4];
        const Eigen::Quaterniond q(got[0], got[1], got[2], got[3]);
        worst = std::max(worst, QuaternionAngle(ref, q));
        EXPECT_NEAR(q.norm(), 1.0, 1e-5);
      }
      // Float |v| carries a relative error of ~1e-7, so the bound grows with the angle.
      EXPECT_LT(worst, 1e-5 + 2e-7 * angles[static_cast<size_t>(c)])
          << "|v| = " << angles[static_cast<size_t>(c)] << " [" << CrowdPoseEvaluator::KernelName(kernel) << "]";
    }
  }
}

TEST(CrowdPoseTest, StartsAsTheAverageGaitAndSetSeriesMatchesSetWeights) {
  const GaitSet& set = WalkerSet();
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(set, 18);
  ASSERT_TRUE(e.ok()) << e.error();
  std::vector<double> phases;
  for (int c = 0; c < 18; ++c) phases.push_back(0.05 * c);
  Outputs fresh(*e);
  ASSERT_TRUE(e->Evaluate(phases, fresh.view()).ok());
  Errors err;
  for (int c = 0; c < 18; ++c) Compare(set, *e, c, std::vector<double>(5, 0.0), phases[static_cast<size_t>(c)], fresh, &err);
  ExpectWithinTolerance(err, "walker, initial state");

  const std::vector<double> w = {1.5, -0.25, 0.0, 0.75, 0.0};
  ASSERT_TRUE(e->SetWeights(4, w).ok());
  ASSERT_TRUE(e->SetSeries(5, *BlendGaits(set, w)).ok());
  phases[5] = phases[4];
  Outputs out(*e);
  ASSERT_TRUE(e->Evaluate(phases, out.view()).ok());
  for (int k = 0; k < e->num_rotations() * 4; ++k) {
    EXPECT_NEAR(out.rotations[static_cast<size_t>(4 * e->num_rotations() * 4 + k)],
                out.rotations[static_cast<size_t>(5 * e->num_rotations() * 4 + k)], 1e-6);
  }
  EXPECT_DOUBLE_EQ(e->frequency_hz(4), e->frequency_hz(5));
  EXPECT_DOUBLE_EQ(e->speed_mps(4), e->speed_mps(5));
}

TEST(CrowdPoseTest, SharedAndOwnSeriesOfOneBlendAgreeOverTheStride) {
  const GaitSet& set = WalkerSet();
  const std::vector<double> w = {1.5, -0.25, 0.0, 0.75, -0.5};
  const int n = 200;  // character 2k its own series, 2k + 1 the shared one, same phase
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(set, n);
  ASSERT_TRUE(e.ok()) << e.error();
  Expected<int> t = e->AddSharedWeights(w);
  ASSERT_TRUE(t.ok()) << t.error();
  std::vector<double> phases;
  for (int c = 0; c < n; ++c) {
    ASSERT_TRUE(c % 2 == 0 ? e->SetWeights(c, w).ok() : e->UseShared(c, *t).ok());
    phases.push_back(-1.0 + 0.02 * (c / 2) + 1e-4 * (c / 2 % 7));  // across samples and strides
  }
  EXPECT_DOUBLE_EQ(e->frequency_hz(0), e->frequency_hz(1));
  for (CrowdPoseKernel kernel : Kernels()) {
    ASSERT_TRUE(e->SetKernel(kernel).ok());
    Outputs out(*e);
    ASSERT_TRUE(e->Evaluate(phases, out.view()).ok());
    const size_t per = static_cast<size_t>(e->num_rotations()) * 4;
    double worst = 0, worst_root = 0;
    for (size_t c = 0; c < static_cast<size_t>(n); c += 2) {
      for (size_t k = 0; k < per; ++k) worst = std::max(worst, double{std::abs(out.rotations[c * per + k] - out.rotations[(c + 1) * per + k])});
      for (size_t k = 0; k < 3; ++k) worst_root = std::max(worst_root, double{std::abs(out.positions[3 * c + k] - out.positions[3 * (c + 1) + k])});
    }
    std::printf("[ crowd    ] own vs shared series, one blend, 100 phases [%s]: quaternions %.3g, root %.3g m\n",
                CrowdPoseEvaluator::KernelName(kernel), worst, worst_root);
    EXPECT_LT(worst, 1e-6) << CrowdPoseEvaluator::KernelName(kernel);
    EXPECT_LT(worst_root, 1e-6) << CrowdPoseEvaluator::KernelName(kernel);
  }
}

TEST(CrowdPoseTest, ACharacterOnASharedSeriesHoldsAtMost64Bytes) {
  const GaitSet& set = WalkerSet();
  Expected<CrowdPoseEvaluator> small = CrowdPoseEvaluator::Create(set, 1000);
  Expected<CrowdPoseEvaluator> large = CrowdPoseEvaluator::Create(set, 11000);
  ASSERT_TRUE(small.ok() && large.ok());
  // Both hold the same one table; the difference is 10000 characters' state.
  const double per_character = static_cast<double>(large->state_bytes() - small->state_bytes()) / 10000.0;
  std::printf("[ crowd    ] state per character on a shared series: %.1f bytes; the table %zu bytes\n", per_character,
              small->state_bytes() - 1000 * static_cast<size_t>(per_character));
  EXPECT_LE(per_character, 64.0);

  // Their own series cost each (2H + 1) m floats; freed slots are reused.
  const std::vector<double> w = {0.5, 0.0, 0.0, 0.5, 0.0};
  for (int c = 0; c < 1000; ++c) ASSERT_TRUE(small->SetWeights(c, w).ok());
  const size_t own = small->state_bytes();
  EXPECT_GE(own, 1000 * static_cast<size_t>(small->dimension()) * (2 * small->harmonics() + 1) * sizeof(float));
  for (int c = 0; c < 1000; c += 3) ASSERT_TRUE(small->UseShared(c, 0).ok());
  for (int c = 999; c >= 0; c -= 3) ASSERT_TRUE(small->SetWeights(c, w).ok());
  EXPECT_LE(small->state_bytes(), own + 1000 * sizeof(int));  // no new blocks, only the free list's room
}

TEST(CrowdPoseTest, MatchesTheDoubleReferenceOnTheSharedClips) {
  const std::vector<std::string> paths = testing::SharedClipPaths();
  ASSERT_FALSE(paths.empty()) << "no clips in " << testing::SharedClipsDir();
  GaitSet set;
  for (const std::string& path : paths) {
    Expected<motion::Motion> m = motion::ReadMotion(path);
    ASSERT_TRUE(m.ok()) << m.error();
    GaitFitOptions o;
    o.name = std::filesystem::path(path).stem().string();
    o.space = set.space;
    Expected<GaitModel> g = FitGait(*m, o);
    ASSERT_TRUE(g.ok()) << path << ": " << g.error();
    ASSERT_TRUE(set.Add(std::move(g).value()).ok());
  }
  const int n = 64, num_gaits = static_cast<int>(set.gaits.size());
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(set, n);
  ASSERT_TRUE(e.ok()) << e.error();
  EXPECT_EQ(e->num_rotations(), 21);  // Hips + 20 joints of the 22-joint rig
  std::mt19937 engine(5);
  std::uniform_real_distribution<double> uw(-0.5, 1.5), up(0.0, 4.0);
  std::uniform_int_distribution<int> pick(0, num_gaits - 1);
  std::vector<std::vector<double>> weights;
  std::vector<double> phases;
  for (int c = 0; c < n; ++c) {
    std::vector<double> w(static_cast<size_t>(num_gaits), 0.0);
    if (c % 2 == 0) {
      for (double& x : w) x = uw(engine);  // every gait weighted
    } else {
      w[static_cast<size_t>(pick(engine))] = 2.5;  // extrapolation of one or two gaits
      w[static_cast<size_t>(pick(engine))] += -1.0;
    }
    ASSERT_TRUE(e->SetWeights(c, w).ok());
    weights.push_back(w);
    phases.push_back(up(engine));
  }
  ExpectEveryKernelMatches(set, &*e, weights, phases, "shared clips, 28 gaits, weights -1..2.5");
}

TEST(CrowdPoseTest, SameInputsGiveBitIdenticalOutputs) {
  const GaitSet& set = WalkerSet();
  const int n = 100;
  auto make = [&] {
    Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(set, n);
    EXPECT_TRUE(e.ok()) << e.error();
    std::mt19937 engine(99);
    std::uniform_real_distribution<double> uw(-1.0, 2.5);
    for (int c = 0; c < n; ++c) {
      std::vector<double> w(5);
      for (double& x : w) x = uw(engine) / 3.0;
      if (c % 3 == 0) {  // a third on shared series
        Expected<int> t = e->AddSharedWeights(w);
        EXPECT_TRUE(t.ok() && e->UseShared(c, *t).ok());
      } else {
        EXPECT_TRUE(e->SetWeights(c, w).ok());
      }
    }
    return std::move(e).value();
  };
  CrowdPoseEvaluator a = make();
  CrowdPoseEvaluator b = make();
  for (CrowdPoseKernel kernel : Kernels()) {
    ASSERT_TRUE(a.SetKernel(kernel).ok());
    ASSERT_TRUE(b.SetKernel(kernel).ok());
    std::vector<double> phases;
    for (int c = 0; c < n; ++c) phases.push_back(0.173 * c - 4.0);
    Outputs first(a), again(a), other(b);
    for (int step = 0; step < 3; ++step) {
      ASSERT_TRUE(a.Evaluate(phases, first.view()).ok());
      ASSERT_TRUE(a.Evaluate(phases, again.view()).ok());
      ASSERT_TRUE(b.Evaluate(phases, other.view()).ok());
      for (const Outputs* o : {&again, &other}) {
        ASSERT_EQ(0, std::memcmp(first.rotations.data(), o->rotations.data(), first.rotations.size() * sizeof(float)))
            << CrowdPoseEvaluator::KernelName(kernel);
        ASSERT_EQ(0, std::memcmp(first.positions.data(), o->positions.data(), first.positions.size() * sizeof(float)))
            << CrowdPoseEvaluator::KernelName(kernel);
      }
      a.AdvancePhases(1.0 / 60.0, phases);
    }
  }
}

TEST(CrowdPoseTest, AutoPicksTheBestSupportedKernel) {
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(WalkerSet(), 2);
  ASSERT_TRUE(e.ok()) << e.error();
  EXPECT_NE(e->kernel(), CrowdPoseKernel::kAuto);
  EXPECT_TRUE(CrowdPoseEvaluator::Supports(e->kernel()));
  EXPECT_EQ(e->kernel(), Kernels().back());
  ASSERT_TRUE(e->SetKernel(CrowdPoseKernel::kBaseline).ok());
  EXPECT_EQ(e->kernel(), CrowdPoseKernel::kBaseline);
  ASSERT_TRUE(e->SetKernel(CrowdPoseKernel::kAuto).ok());
  EXPECT_EQ(e->kernel(), Kernels().back());
  std::printf("[ crowd    ] kernels on this CPU:");
  for (CrowdPoseKernel k : Kernels()) std::printf(" %s", CrowdPoseEvaluator::KernelName(k));
  std::printf("\n");
}

TEST(CrowdPoseTest, NonFinitePhasesGiveNonFinitePosesForThatCharacterOnly) {
  // Characters 0-2 on the shared average, 3-5 with series of their own.
  Expected<CrowdPoseEvaluator> e = CrowdPoseEvaluator::Create(WalkerSet(), 6);
  ASSERT_TRUE(e.ok()) << e.error();
  for (int c = 3; c < 6; ++c) ASSERT_TRUE(e->SetWeights(c, std::vector<double>(5, 0.0)).ok());
  Outputs out(*e);
  ASSERT_TRUE(e->Evaluate(std::vector<double>{0.2, kNaN, kInf, 0.2, -kInf, kNaN}, out.view()).ok());
  const size_t per = static_cast<size_t>(e->num_rotations()) * 4;
  for (size_t first : {size_t{0}, size_t{3}}) {
    for (size_t k = 0; k < per; ++k) {
      EXPECT_TRUE(std::isfinite(out.rotations[first * per + k]));
      EXPECT_FALSE(std::isfinite(out.rotations[(first + 1) * per + k]));
      EXPECT_FALSE(std::isfinite(out.rotations[(first + 2) * per + k]));
    }
    EXPECT_TRUE(std::isfinite(out.positions[3 * first]));
    EXPECT_FALSE(std::isfinite(out.positions[3 * (first + 1)]));
    EXPECT_FALSE(std::isfinite(out.positions[3 * (first + 2)]));
  }
}

}  // namespace
}  // namespace gaitspace::gait
