#include "gaitspace/render/walk_input.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "controllers/forward_check.h"
#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/physics/contact_cleanup.h"

namespace gaitspace::render {

namespace {

// A clip's strides are asked for by time: a take gives at most its steady segment, but a loop
// is played for every stride asked (1000 strides of a one-stride loop took 20 s to sample).
// No walk or run strides faster than this (sprinters: about 2.5 strides per second).
constexpr double kShortestStride_s = 0.4;

bool IsJson(const std::string& path) { return std::filesystem::path(path).extension() == ".json"; }

}  // namespace

std::vector<std::string> WalkInput::GaitNames() const {
  std::vector<std::string> names;
  if (set) {
    for (const gait::GaitModel& g : set->gaits) names.push_back(g.name);
  }
  return names;
}

Expected<WalkInput> LoadWalkInput(const std::string& path, const physics::HumanoidOptions& options) {
  WalkInput in;
  in.path = path;
  Expected<physics::Humanoid> humanoid = Error{""};
  if (IsJson(path)) {
    Expected<gait::GaitSet> set = gait::ReadGaitSet(path);
    if (!set) return std::move(set).take_error();
    if (set->gaits.empty()) return Error{path + ": the gait set holds no gaits"};
    in.set = std::move(set).value();
    humanoid = physics::BuildSetHumanoid(*in.set, options);
  } else {
    Expected<motion::Motion> clip = motion::ReadMotion(path);
    if (!clip) return std::move(clip).take_error();
    in.clip = std::move(clip).value();
    humanoid = physics::BuildClipHumanoid(*in.clip, options);
  }
  if (!humanoid) return Error{path + ": humanoid: " + humanoid.error()};
  in.humanoid = std::move(humanoid).value();
  Expected<physics::MjModelPtr> model = physics::LoadModel(in.humanoid);
  if (!model) return Error{path + ": " + model.error()};
  in.model = std::move(model).value();
  return in;
}

Expected<std::vector<double>> ParseInputWeights(const WalkInput& input, const std::string& text) {
  if (!input.set) {
    if (!text.empty()) return Error{input.path + ": --weights applies to a gait set (SET.json), not to a clip"};
    return std::vector<double>{};
  }
  std::vector<double> weights(input.set->gaits.size(), 0.0);
  if (text.empty()) return weights;
  Expected<std::vector<gait::GaitWeight>> parsed = gait::ParseWeights(text);
  if (!parsed) return std::move(parsed).take_error();
  // BlendGaits owns the rules for names (unknown, repeated) and their message.
  if (Expected<gait::PostureSeries> check = gait::BlendGaits(*input.set, *parsed); !check) {
    return Error{input.path + ": " + check.error()};
  }
  for (const gait::GaitWeight& w : *parsed) weights[static_cast<size_t>(input.set->Find(w.name))] = w.weight;
  return weights;
}

Expected<WalkReference> BuildWalkReference(const WalkInput& input, const std::vector<double>& weights,
                                           double min_seconds, bool clean_feet) {
  physics::ReferenceOptions ro;
  ro.dt_s = input.model->opt.timestep;
  WalkReference out;
  if (!input.set) {
    ro.cycles = std::max(2, static_cast<int>(std::ceil(min_seconds / kShortestStride_s)) + 1);
    Expected<physics::Reference> r = physics::ReferenceFromClip(input.humanoid, input.model.get(), *input.clip, ro);
    if (!r) return Error{input.path + ": " + r.error()};
    out.reference = std::move(r).value();
    return out;
  }
  Expected<gait::PostureSeries> blend = gait::BlendGaits(*input.set, weights);
  if (!blend) return Error{input.path + ": " + blend.error()};
  ro.cycles = std::max(2, static_cast<int>(std::ceil(min_seconds / blend->period_s())) + 1);
  Expected<physics::Reference> r =
      physics::ReferenceFromGait(input.humanoid, input.model.get(), *blend, *input.set->space, ro);
  if (!r) return Error{input.path + ": " + r.error()};
  out.reference = std::move(r).value();
  if (!clean_feet) return out;
  Expected<physics::Reference> cleaned =
      physics::CleanFootContacts(input.humanoid, input.model.get(), out.reference, physics::ContactCleanupOptions{});
  if (cleaned) {
    out.reference = std::move(cleaned).value();
  } else {
    out.note = "feet not cleaned: " + cleaned.error();
  }
  return out;
}

Expected<physics::CheckResult> CheckWalk(const WalkInput& input, const std::vector<double>& weights) {
  const controllers::ForwardOptions forward;
  physics::CheckOptions options;
  options.keep_reference = true;
  options.thresholds = controllers::DefaultThresholdsFor(forward);
  Expected<physics::CheckResult> r = Error{""};
  if (!input.set) {
    r = physics::CheckClip(input.humanoid, input.model.get(), *input.clip, options);
  } else {
    Expected<gait::PostureSeries> blend = gait::BlendGaits(*input.set, weights);
    if (!blend) return Error{input.path + ": " + blend.error()};
    r = physics::CheckGait(input.humanoid, input.model.get(), *blend, *input.set->space, options);
  }
  r = controllers::WithForwardTier(input.humanoid, input.model.get(), forward, options.thresholds, std::move(r));
  if (!r) return Error{input.path + ": " + r.error()};
  return r;
}

}  // namespace gaitspace::render
