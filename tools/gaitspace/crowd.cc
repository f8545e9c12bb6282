// gaitspace crowd SET.json --characters N --seconds S [--fps F] [--weights NAME=W,... [--own-series]
// | --random [--range LO:HI] [--seed K] [--blends B]] [--json]: evaluates a crowd of N walkers
// for S seconds with the crowd evaluator (gait/crowd_pose.h) and reports its poses per second
// against the naive per-gait baseline (gait/crowd_baseline.h) on the same characters, and how far
// the two poses are apart. Characters with one blend share its series (--weights, --blends);
// --own-series gives each its own copy, the rate without sharing. Exit 0 done, 2 bad input.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <span>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "commands.h"
#include "experiments/weight_sampler.h"
#include "gaitspace/gait/crowd_baseline.h"
#include "gaitspace/gait/crowd_pose.h"
#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_set.h"

namespace gaitspace::cli {

namespace {

struct CrowdArgs {
  std::string set;
  int characters = 1000;
  double seconds = 10;
  double fps = 60;
  std::string weights;  // every character the same
  bool random = false;
  std::string range = "-0.5:1.5";
  unsigned seed = 1;
  int blends = 0;           // --random: 0 = every character its own weights, else B shared blends
  bool own_series = false;  // no sharing, even of one blend
  int baseline_characters = 1000;
  bool json = false;
};

using Clock = std::chrono::steady_clock;

// Output arrays for n characters of a crowd with these sizes.
struct Poses {
  std::vector<float> rotations, roots, angles;
  Poses(size_t n, int rotations_per, int angles_per)
      : rotations(n * static_cast<size_t>(rotations_per) * 4), roots(n * 3), angles(n * static_cast<size_t>(angles_per)) {}
  gait::CrowdPoseOutput view() { return {rotations, roots, angles}; }
};

// Largest angle (rad) between the two evaluations' quaternions (sign-free).
double WorstAngle(std::span<const float> a, std::span<const float> b) {
  double worst = 0;
  for (size_t k = 0; k + 3 < std::min(a.size(), b.size()); k += 4) {
    const Eigen::Quaterniond p(a[k], a[k + 1], a[k + 2], a[k + 3]), q(b[k], b[k + 1], b[k + 2], b[k + 3]);
    const Eigen::Quaterniond d = p.normalized().conjugate() * q.normalized();
    worst = std::max(worst, 2 * std::atan2(d.vec().norm(), std::abs(d.w())));
  }
  return worst;
}

int RunCrowd(const CrowdArgs& a) {
  if (a.random == !a.weights.empty()) return Fail("crowd: give exactly one of --weights and --random");
  Expected<gait::GaitSet> set = gait::ReadGaitSet(a.set);
  if (!set) return Fail(set.error());
  if (a.blends > 0 && !a.random) return Fail("crowd: --blends needs --random");
  const size_t g = set->gaits.size(), n = static_cast<size_t>(a.characters);
  // The distinct blends (in the set's order) and each character's: character c has blend c mod B.
  std::vector<double> blends;
  std::mt19937_64 rng(a.seed);
  if (a.random) {
    experiments::WeightRange r;
    if (Status st = experiments::ParseInterval(a.range, "--range", &r); !st) return Fail(st.error());
    if (!(r.lo <= r.hi)) return Fail("--range: LO must not exceed HI");
    std::uniform_real_distribution<double> u(r.lo, r.hi);
    blends.resize((a.blends > 0 ? static_cast<size_t>(a.blends) : n) * g);
    for (double& w : blends) w = u(rng);
  } else {
    Expected<std::vector<gait::GaitWeight>> parsed = gait::ParseWeights(a.weights);
    if (!parsed) return Fail(parsed.error());
    Expected<std::vector<double>> one = gait::WeightsInSetOrder(*set, *parsed);
    if (!one) return Fail(a.set + ": " + one.error());
    blends = std::move(one).value();
  }
  const size_t num_blends = blends.size() / g;
  const bool share = num_blends < n && !a.own_series;
  std::vector<double> weights(n * g);
  for (size_t c = 0; c < n; ++c) {
    std::copy_n(blends.begin() + static_cast<std::ptrdiff_t>(c % num_blends * g), g,
                weights.begin() + static_cast<std::ptrdiff_t>(c * g));
  }
  std::vector<double> phases(n);
  std::uniform_real_distribution<double> up(0.0, 1.0);
  for (double& p : phases) p = up(rng);

  Expected<gait::CrowdPoseEvaluator> crowd = gait::CrowdPoseEvaluator::Create(*set, a.characters);
  if (!crowd) return Fail(a.set + ": " + crowd.error());
  std::vector<int> shared;  // blend b's shared series
  for (size_t b = 0; share && b < num_blends; ++b) {
    Expected<int> t = crowd->AddSharedWeights(std::span(blends).subspan(b * g, g));
    if (!t) return Fail(a.set + ": blend " + std::to_string(b) + ": " + t.error());
    shared.push_back(*t);
  }
  for (size_t c = 0; c < n; ++c) {
    const int character = static_cast<int>(c);
    Status st = share ? crowd->UseShared(character, shared[c % num_blends])
                      : crowd->SetWeights(character, std::span(weights).subspan(c * g, g));
    if (!st) return Fail(a.set + ": character " + std::to_string(c) + ": " + st.error());
  }
  const int frames = std::max(1, static_cast<int>(std::lround(a.seconds * a.fps)));
  const double dt = 1.0 / a.fps;

  // The baseline on the first characters, from the same phases: its first frame is compared.
  const int nb = std::min(a.characters, a.baseline_characters);
  Expected<gait::NaiveCrowdPose> naive = gait::NaiveCrowdPose::Create(*set, std::span(weights).first(static_cast<size_t>(nb) * g), nb);
  if (!naive) return Fail(a.set + ": " + naive.error());
  Poses fast(n, crowd->num_rotations(), crowd->num_angles()), slow(static_cast<size_t>(nb), naive->num_rotations(), naive->num_angles());
  std::vector<double> slow_phases(phases.begin(), phases.begin() + nb);
  if (Status st = crowd->Evaluate(phases, fast.view()); !st) return Fail(st.error());
  naive->Evaluate(slow_phases, slow.view());
  const double worst = WorstAngle(fast.rotations, slow.rotations);  // the baseline's characters come first

  auto start = Clock::now();
  for (int f = 0; f < frames; ++f) {
    crowd->AdvancePhases(dt, phases);
    if (Status st = crowd->Evaluate(phases, fast.view()); !st) return Fail(st.error());
  }
  const double fast_s = std::chrono::duration<double>(Clock::now() - start).count();
  // The baseline for as many frames as fit in the collapsed run's time, at least one.
  start = Clock::now();
  int slow_frames = 0;
  do {
    naive->AdvancePhases(dt, slow_phases);
    naive->Evaluate(slow_phases, slow.view());
    ++slow_frames;
  } while (slow_frames < frames && std::chrono::duration<double>(Clock::now() - start).count() < std::max(fast_s, 0.5));
  const double slow_s = std::chrono::duration<double>(Clock::now() - start).count();
  for (float v : fast.rotations) {
    if (!std::isfinite(v)) return Fail(a.set + ": the crowd's poses are not finite (weights too far outside the set?)");
  }
  const double rate = static_cast<double>(n) * frames / fast_s, base = static_cast<double>(nb) * slow_frames / slow_s;
  if (a.json) {
    const nlohmann::json j = {{"set", a.set}, {"characters", n}, {"gaits", g}, {"frames", frames}, {"fps", a.fps},
                              {"kernel", gait::CrowdPoseEvaluator::KernelName(crowd->kernel())},
                              {"poses_per_s", rate}, {"baseline_poses_per_s", base}, {"speedup", rate / base},
                              {"baseline_characters", nb}, {"baseline_frames", slow_frames},
                              {"max_angle_vs_baseline_rad", worst}, {"shared_series", share ? num_blends : 0},
                              {"bytes_per_character", static_cast<double>(crowd->state_bytes()) / static_cast<double>(n)}};
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    const std::string series = share ? std::to_string(num_blends) + " shared series" : "a series each";
    std::printf("crowd: %zu characters x %d frames (%.3g s at %g fps), %zu gaits, %s (%.0f B/character): %.3g poses/s "
                "on one core (%s kernel); naive per-gait baseline %.3g poses/s (%.1fx); poses agree to %.2g rad\n",
                n, frames, frames / a.fps, a.fps, g, series.c_str(),
                static_cast<double>(crowd->state_bytes()) / static_cast<double>(n), rate,
                gait::CrowdPoseEvaluator::KernelName(crowd->kernel()), base, rate / base, worst);
  }
  return kExitOk;
}

}  // namespace

void RegisterCrowd(CLI::App& app, Runner* run) {
  auto a = std::make_shared<CrowdArgs>();
  CLI::App* sub = app.add_subcommand("crowd", "Evaluate a crowd of blended walkers; poses/s against the naive per-gait baseline");
  sub->add_option("set", a->set, "Gait set JSON")->required();
  sub->add_option("--characters", a->characters, "Characters in the crowd")->capture_default_str()->check(CLI::Range(1, gait::CrowdPoseEvaluator::kMaxCharacters));
  sub->add_option("--seconds", a->seconds, "Seconds of walk to evaluate")->capture_default_str()->check(CLI::Range(0.001, 3600.0));
  sub->add_option("--fps", a->fps, "Frames per second")->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  sub->add_option("--weights", a->weights, "NAME=W,...: every character the same blend (one shared series)");
  sub->add_flag("--random", a->random, "Every character its own weights, uniform in --range per gait");
  sub->add_option("--range", a->range, "LO:HI of --random's weights")->capture_default_str();
  sub->add_option("--seed", a->seed, "Seed of --random's weights and of the start phases")->capture_default_str();
  sub->add_option("--blends", a->blends, "--random: B random blends, shared (character c has blend c mod B); 0: one each")
      ->capture_default_str()
      ->check(CLI::Range(0, gait::CrowdPoseEvaluator::kMaxCharacters));
  sub->add_flag("--own-series", a->own_series, "Every character its own copy of its blend's series (no sharing)");
  sub->add_option("--baseline-characters", a->baseline_characters, "Characters the naive baseline evaluates (it is ~20x slower)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  sub->add_flag("--json", a->json, "The figures as JSON");
  sub->callback([a, run] { *run = [a] { return RunCrowd(*a); }; });
}

}  // namespace gaitspace::cli
