// A program outside gaitspace's tree, built against the installed library only (issue 17):
// through the umbrella header it fits two clips into a gait set, blends it, checks the blend
// (kinematic and inverse-dynamics tiers) and evaluates a crowd, as a user's program would.
// tests/install/install_test.sh builds it twice (CMake package, pkg-config) and compares what
// it writes with the `gaitspace` tool's own output.
//
// Usage: consumer A.bvh B.bvh NAME_A NAME_B WEIGHTS OUT_DIR
//   writes OUT_DIR/set.json (as `gaitspace fit A B`) and OUT_DIR/blend.bvh (as `gaitspace blend
//   SET --weights WEIGHTS --feet raw --bvh`); prints "verdict: ..." (as `check SET --weights
//   WEIGHTS --controller none --cycles 4`) and the crowd's poses per second.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "gaitspace/gaitspace.h"

namespace {

int Fail(const std::string& message) {
  std::fprintf(stderr, "consumer: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) return Fail("usage: consumer A.bvh B.bvh NAME_A NAME_B WEIGHTS OUT_DIR");
  using namespace gaitspace;
  const std::string out = argv[6];

  // Fit: one model per clip in one posture space, with `gaitspace fit`'s walk form (8 PCs, H = 3).
  gait::GaitSet set;
  for (int i = 0; i < 2; ++i) {
    Expected<motion::Motion> clip = motion::ReadMotion(argv[1 + i]);
    if (!clip) return Fail(clip.error());
    gait::GaitFitOptions options;
    options.name = argv[3 + i];
    options.num_components = 8;
    options.harmonics = 3;
    options.space = set.space;
    gait::GaitFitSummary summary;
    Expected<gait::GaitModel> model = gait::FitGait(*clip, options, &summary);
    if (!model) return Fail(std::string(argv[1 + i]) + ": " + model.error());
    if (Status st = set.Add(std::move(model).value(), summary); !st) return Fail(st.error());
  }
  if (Status st = gait::WriteGaitSet(out + "/set.json", set); !st) return Fail(st.error());

  // Blend and sample (the raw blend, no clean-up): what an engine plays.
  Expected<std::vector<gait::GaitWeight>> weights = gait::ParseWeights(argv[5]);
  if (!weights) return Fail(weights.error());
  Expected<gait::PostureSeries> blend = gait::BlendGaits(set, *weights);
  if (!blend) return Fail(blend.error());
  Expected<motion::Motion> walk = gait::SampleGait(*blend, *set.space, {});
  if (!walk) return Fail(walk.error());
  if (Status st = motion::WriteMotion(out + "/blend.bvh", *walk); !st) return Fail(st.error());

  // Check: the pipeline `check` runs, without the forward tier, over four strides.
  controllers::JudgeOptions judge;
  judge.forward.reset();
  judge.check.reference.cycles = 4;
  judge.check.thresholds = controllers::DefaultThresholdsFor(judge.forward);  // as `check --controller none`
  Expected<controllers::Subject> subject = controllers::Subject::FromSet(set, judge, out + "/set.json");
  if (!subject) return Fail(subject.error());
  Expected<std::vector<double>> w = subject->ParseWeights(argv[5]);
  if (!w) return Fail(w.error());
  Expected<physics::CheckResult> check = subject->Check(*w);
  if (!check) return Fail(check.error());
  std::printf("verdict: %s\n", std::string(physics::VerdictName(check->verdict.kind)).c_str());
  for (const std::string& reason : check->verdict.reasons) std::printf("  reason: %s\n", reason.c_str());

  // Crowd: 1000 characters, one second at 60 Hz: the odd ones with random weights in
  // [-0.5, 1.5] each, the even ones sharing the checked blend's series.
  constexpr int kCharacters = 1000, kFrames = 60;
  Expected<gait::CrowdPoseEvaluator> crowd = gait::CrowdPoseEvaluator::Create(set, kCharacters);
  if (!crowd) return Fail(crowd.error());
  Expected<int> shared = crowd->AddSharedWeights(*w);
  if (!shared) return Fail(shared.error());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uw(-0.5, 1.5);
  for (int c = 0; c < kCharacters; ++c) {
    const std::vector<double> cw = {uw(rng), uw(rng)};
    if (Status st = c % 2 == 0 ? crowd->UseShared(c, *shared) : crowd->SetWeights(c, cw); !st) return Fail(st.error());
  }
  std::vector<float> rotations(static_cast<size_t>(kCharacters * crowd->num_rotations() * 4));
  std::vector<float> roots(static_cast<size_t>(kCharacters * 3));
  std::vector<float> angles(static_cast<size_t>(kCharacters * crowd->num_angles()));
  std::vector<double> phases(kCharacters, 0.0);
  const auto start = std::chrono::steady_clock::now();
  for (int f = 0; f < kFrames; ++f) {
    if (Status st = crowd->Evaluate(phases, {rotations, roots, angles}); !st) return Fail(st.error());
    crowd->AdvancePhases(1.0 / kFrames, phases);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (float v : rotations) {
    if (!std::isfinite(v)) return Fail("the crowd's poses are not finite");
  }
  std::printf("crowd: %d characters x %d frames, %.3g poses/s (%s kernel), %zu bytes of state\n", kCharacters, kFrames,
              kCharacters * kFrames / seconds, gait::CrowdPoseEvaluator::KernelName(crowd->kernel()),
              crowd->state_bytes());
  return 0;
}
