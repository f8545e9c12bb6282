#include "controllers/subject.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/physics/contact_cleanup.h"

namespace gaitspace::controllers {

namespace {

// A clip's strides are asked for by time: a take gives at most its steady segment, but a loop
// is played for every stride asked (1000 strides of a one-stride loop took 20 s to sample).
// No walk or run strides faster than this (sprinters: about 2.5 strides per second).
constexpr double kShortestStride_s = 0.4;

int StridesCovering(double seconds, double stride_s) {
  return std::max(2, static_cast<int>(std::ceil(seconds / stride_s)) + 1);
}

}  // namespace

bool JudgeOptions::IsValid(std::string* error) const {
  return check.IsValid(error) && (!forward || forward->IsValid(error));
}

Expected<Subject> Subject::Built(Subject s) {
  if (Status st = s.Build(); !st) return Error{st.error()};
  return s;
}

Expected<Subject> Subject::FromSet(gait::GaitSet set, JudgeOptions options, std::string name) {
  Subject s(std::move(options), std::move(name));
  s.set_ = std::move(set);
  return Built(std::move(s));
}

Expected<Subject> Subject::FromClip(motion::Motion clip, JudgeOptions options, std::string name) {
  Subject s(std::move(options), std::move(name));
  s.clip_ = std::move(clip);
  return Built(std::move(s));
}

Expected<Subject> Subject::Load(const std::string& path, JudgeOptions options,
                                const motion::ConventionOptions& conventions) {
  if (std::filesystem::path(path).extension() == ".json") {
    Expected<gait::GaitSet> set = gait::ReadGaitSet(path);
    if (!set) return std::move(set).take_error();
    if (set->gaits.empty()) return Error{path + ": the gait set holds no gaits"};
    return FromSet(std::move(set).value(), std::move(options), path);
  }
  Expected<motion::Motion> clip = motion::ReadMotion(path, conventions);
  if (!clip) return std::move(clip).take_error();
  return FromClip(std::move(clip).value(), std::move(options), path);
}

Status Subject::Build() {
  std::string why;
  if (!options_.IsValid(&why)) return Error{why};
  options_.check.keep_reference = options_.forward.has_value();
  Expected<physics::Humanoid> humanoid = Error{""};
  if (set_) {
    if (!set_->space || set_->gaits.empty()) return Error{name_ + ": the gait set is empty"};
    humanoid = physics::BuildSetHumanoid(*set_, options_.check.humanoid);
  } else {
    Expected<gait::GaitCycles> cycles = gait::FindGaitCyclesOrWholeClip(*clip_, options_.check.reference.cycle);
    if (!cycles) return Error{name_ + ": humanoid: " + cycles.error()};
    cycles_ = std::move(cycles).value();
    humanoid = physics::BuildClipHumanoid(*clip_, *cycles_, options_.check.humanoid);
  }
  if (!humanoid) return Error{name_ + ": humanoid: " + humanoid.error()};
  humanoid_ = std::move(humanoid).value();
  Expected<physics::MjModelPtr> model = physics::LoadModel(humanoid_);
  if (!model) return Error{name_ + ": " + model.error()};
  model_ = std::move(model).value();
  return Status::Ok();
}

std::vector<std::string> Subject::GaitNames() const {
  std::vector<std::string> names;
  if (set_) {
    for (const gait::GaitModel& g : set_->gaits) names.push_back(g.name);
  }
  return names;
}

Expected<std::vector<double>> Subject::ParseWeights(const std::string& text) const {
  if (!set_) {
    if (!text.empty()) return Error{name_ + ": --weights applies to a gait set (SET.json), not to a clip"};
    return std::vector<double>{};
  }
  if (text.empty()) return std::vector<double>(set_->gaits.size(), 0.0);
  Expected<std::vector<gait::GaitWeight>> parsed = gait::ParseWeights(text);
  if (!parsed) return std::move(parsed).take_error();
  // gait_blend.h owns the rules for names (unknown, repeated) and blends, and their messages.
  Expected<std::vector<double>> weights = gait::WeightsInSetOrder(*set_, *parsed);
  if (!weights) return Error{name_ + ": " + weights.error()};
  if (Expected<gait::PostureSeries> check = gait::BlendGaits(*set_, *weights); !check) {
    return Error{name_ + ": " + check.error()};
  }
  return weights;
}

Expected<gait::PostureSeries> Subject::Blend(const std::vector<double>& weights) const {
  if (!set_) return Error{"a clip has no blends"};
  return gait::BlendGaits(*set_, weights);
}

Expected<physics::CheckResult> Subject::Check(const std::vector<double>& weights, std::vector<TraceRow>* trace) const {
  const physics::CheckOptions& o = options_.check;
  Expected<physics::CheckResult> r = Error{""};
  if (set_) {
    Expected<gait::PostureSeries> blend = Blend(weights);
    if (!blend) return Error{"blend: " + blend.error()};
    r = physics::MeasureGait(humanoid_, model_.get(), *blend, *set_->space, o);
  } else {
    if (!weights.empty()) return Error{"a clip takes no weights"};
    r = physics::MeasureClip(humanoid_, model_.get(), *clip_, *cycles_, o);
  }
  if (!r) return r;
  // An unstable motion is not simulated: its verdict is known.
  if (options_.forward && !physics::IsUnstable(*r)) {
    if (Status st = AddForwardTier(humanoid_, model_.get(), *options_.forward, &*r, trace); !st) {
      return Error{st.error()};
    }
  }
  physics::JudgeCheck(o.thresholds, &*r);
  return r;
}

Expected<ShownReference> Subject::Reference(const std::vector<double>& weights, double min_seconds,
                                            bool clean_feet) const {
  physics::ReferenceOptions ro = options_.check.reference;
  ro.dt_s = model_->opt.timestep;
  ShownReference out;
  if (!set_) {
    ro.cycles = StridesCovering(min_seconds, kShortestStride_s);
    Expected<physics::Reference> r = physics::ReferenceFromClip(humanoid_, model_.get(), *clip_, *cycles_, ro);
    if (!r) return Error{name_ + ": " + r.error()};
    out.reference = std::move(r).value();
    return out;
  }
  Expected<gait::PostureSeries> blend = Blend(weights);
  if (!blend) return Error{name_ + ": " + blend.error()};
  ro.cycles = StridesCovering(min_seconds, blend->period_s());
  Expected<physics::Reference> r = physics::ReferenceFromGait(humanoid_, model_.get(), *blend, *set_->space, ro);
  if (!r) return Error{name_ + ": " + r.error()};
  out.reference = std::move(r).value();
  if (!clean_feet) return out;
  const physics::ContactCleanupOptions cleanup = options_.check.contact_cleanup.value_or(physics::ContactCleanupOptions{});
  Expected<physics::Reference> cleaned = physics::CleanFootContacts(humanoid_, model_.get(), out.reference, cleanup);
  if (cleaned) {
    out.reference = std::move(cleaned).value();
  } else {
    out.note = "feet not cleaned: " + cleaned.error();
  }
  return out;
}

Expected<physics::JudgedMotion> Subject::SampleJudged(const std::vector<double>& weights,
                                                      const gait::GaitSamplingOptions& sampling) const {
  Expected<gait::PostureSeries> blend = Blend(weights);
  if (!blend) return std::move(blend).take_error();
  return physics::SampleJudgedGait(humanoid_, model_.get(), *blend, *set_->space, sampling,
                                   options_.check.contact_cleanup);
}

}  // namespace gaitspace::controllers
