#include "gaitspace/physics/check.h"

#include <algorithm>
#include <cmath>

#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_sampling.h"
#include "gaitspace/gait/gait_cycles.h"
#include "gaitspace/motion/body_measures.h"

namespace gaitspace::physics {

bool CheckOptions::IsValid(std::string* error) const {
  return humanoid.IsValid(error) && reference.IsValid(error) && kinematic.IsValid(error) &&
         inverse_dynamics.IsValid(error) && (!contact_cleanup || contact_cleanup->IsValid(error));
}

namespace {

std::vector<Eigen::Matrix3d> References(const gait::PostureSpace& space) {
  std::vector<Eigen::Matrix3d> refs;
  for (int j = 0; j < space.skeleton().num_joints(); ++j) refs.push_back(space.reference(j));
  return refs;
}

// A frame with no sole point on the floor is flight, not a failure, when the body falls freely:
// no contact can act, so the root force the motion needs must be ~0 (its centre of mass follows
// gravity; notes/gait-events-and-contacts.md). airborne_frac then counts only the airborne
// frames that need a force (a walk raised off the floor: ~1 body weight), flight_frac the
// others, both over the inverse-dynamics frames.
void CountFlight(const Humanoid& humanoid, const mjModel* m, const Reference& reference, const std::vector<bool>& airborne,
                 const InverseDynamicsResult& id, MetricSet* metrics) {
  const double weight = humanoid.total_mass_kg * std::abs(m->opt.gravity[2]);
  int unsupported = 0, flight = 0;
  for (const InverseDynamicsFrame& f : id.frames) {
    const long t = std::lround(f.time_s / reference.dt_s);
    if (t < 0 || t >= static_cast<long>(airborne.size()) || !airborne[static_cast<size_t>(t)]) continue;
    (f.residual_force.norm() <= kFreeFallToleranceBw * weight ? flight : unsupported) += 1;
  }
  const double frames = std::max<double>(1, static_cast<double>(id.frames.size()));
  metrics->Set("airborne_frac", unsupported / frames);
  metrics->Set("flight_frac", flight / frames);
}

Expected<CheckResult> RunTiers(const Humanoid& humanoid, const mjModel* m, const Reference& reference,
                            const CheckOptions& options) {
  CheckResult out;
  out.reference_duration_s = reference.duration_s();
  if (const int bad = reference.NonFiniteFrames(); bad > 0) {
    out.instabilities = {"the reference is not finite in " + std::to_string(bad) + " of " +
                         std::to_string(reference.num_frames) + " frames"};
    return out;
  }
  std::unique_ptr<mjData, MjDataDeleter> d(mj_makeData(m));
  if (!d) return Error{"cannot allocate MuJoCo data"};
  std::vector<bool> airborne;
  out.metrics.Merge(KinematicMetrics(humanoid, m, d.get(), reference, options.kinematic, &airborne));
  out.tiers_run.emplace_back(TierName(Tier::kKinematic));
  std::vector<std::string> instabilities;
  Expected<InverseDynamicsResult> id = InverseDynamics(humanoid, m, reference, options.inverse_dynamics);
  if (id) {
    out.metrics.Merge(id->metrics);
    CountFlight(humanoid, m, reference, airborne, *id, &out.metrics);
    out.inverse_dynamics = std::move(id).value();
    out.tiers_run.emplace_back(TierName(Tier::kInverseDynamics));
  } else {
    instabilities.push_back("inverse dynamics: " + id.error());
  }
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number > 0) instabilities.push_back("MuJoCo warning " + std::to_string(i));
  }
  out.instabilities = std::move(instabilities);
  if (options.keep_reference) out.reference = reference;
  return out;
}

}  // namespace

void JudgeCheck(const ThresholdTable& thresholds, CheckResult* result) {
  result->verdict = Judge(result->metrics, thresholds, result->instabilities);
  if (result->verdict.kind == VerdictKind::kUnstable) return;  // it says why already
  if (!result->findings.empty()) result->verdict.kind = VerdictKind::kImplausible;
  result->verdict.reasons.insert(result->verdict.reasons.end(), result->findings.begin(), result->findings.end());
}

Expected<Humanoid> BuildSetHumanoid(const gait::GaitSet& set, const HumanoidOptions& options) {
  if (!set.space || set.gaits.empty()) return Error{"the gait set is empty"};
  Expected<gait::PostureSeries> average = gait::BlendGaits(set, std::vector<double>(set.gaits.size(), 0.0));
  if (!average) return std::move(average).take_error();
  gait::GaitSamplingOptions so;
  so.cycles = 2;
  so.fps = 60;
  Expected<motion::Motion> samples = gait::SampleGait(*average, *set.space, so);
  if (!samples) return std::move(samples).take_error();
  return BuildHumanoid(*samples, References(*set.space), options);
}

bool IsUnstable(const CheckResult& result) {
  return !result.instabilities.empty() || !result.metrics.NonFinite().empty();
}

Expected<Humanoid> BuildClipHumanoid(const motion::Motion& clip, const HumanoidOptions& options,
                                     const gait::GaitCycleOptions& cycle) {
  Expected<gait::GaitCycles> cycles = gait::FindGaitCyclesOrWholeClip(clip, cycle);
  if (!cycles) return std::move(cycles).take_error();
  return BuildClipHumanoid(clip, *cycles, options);
}

Expected<Humanoid> BuildClipHumanoid(const motion::Motion& clip, const gait::GaitCycles& cycles,
                                     const HumanoidOptions& options) {
  const motion::BodyMeasures body = motion::MeasureBody({clip.skeleton, clip.clip}, clip.X_WS());
  if (body.body_root < 0) return Error{"no body root found"};
  const gait::WalkSegment* seg = &cycles.segment;
  const motion::Motion& source = cycles.Source(clip);  // straightened, or given its travel
  Expected<gait::PostureSpace> space =
      gait::PostureSpace::Create(source, body.body_root, seg->frame, seg->first_frame, seg->num_frames);
  if (!space) return std::move(space).take_error();
  return BuildHumanoid(source, References(*space), options);
}

Expected<CheckResult> MeasureGait(const Humanoid& humanoid, const mjModel* m, const gait::PostureSeries& series,
                                  const gait::PostureSpace& space, const CheckOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  Expected<Reference> r = ReferenceFromGait(humanoid, m, series, space, options.reference);
  if (!r) return std::move(r).take_error();
  if (!options.contact_cleanup) return RunTiers(humanoid, m, *r, options);
  ContactCleanupSummary summary;
  Expected<Reference> cleaned = CleanFootContacts(humanoid, m, *r, *options.contact_cleanup, &summary);
  // Feet the legs cannot plant are a finding about the blend, not an input error: judge the
  // blend's own feet then, and say why they were not cleaned.
  Expected<CheckResult> out = RunTiers(humanoid, m, cleaned ? *cleaned : *r, options);
  if (!out) return out;
  out->cleanup = summary;
  out->metrics.Set("cleanup_foot_shift_m", summary.max_correction_m);
  out->metrics.Set("cleanup_root_drop_m", summary.max_root_drop_m);
  if (!cleaned) out->findings.push_back("feet not cleaned: " + cleaned.error());
  return out;
}

Expected<CheckResult> MeasureClip(const Humanoid& humanoid, const mjModel* m, const motion::Motion& clip,
                                  const gait::GaitCycles& cycles, const CheckOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  Expected<Reference> r = ReferenceFromClip(humanoid, m, clip, cycles, options.reference);
  if (!r) return std::move(r).take_error();
  Expected<CheckResult> out = RunTiers(humanoid, m, *r, options);
  if (out) out->gait_rule = r->gait_rule;
  return out;
}

Expected<CheckResult> MeasureReference(const Humanoid& humanoid, const mjModel* m, const Reference& reference,
                                       const CheckOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  return RunTiers(humanoid, m, reference, options);
}

namespace {

Expected<CheckResult> Judged(Expected<CheckResult> r, const CheckOptions& options) {
  if (r) JudgeCheck(options.thresholds, &*r);
  return r;
}

}  // namespace

Expected<CheckResult> CheckGait(const Humanoid& humanoid, const mjModel* m, const gait::PostureSeries& series,
                                const gait::PostureSpace& space, const CheckOptions& options) {
  return Judged(MeasureGait(humanoid, m, series, space, options), options);
}

Expected<CheckResult> CheckClip(const Humanoid& humanoid, const mjModel* m, const motion::Motion& clip,
                                const CheckOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  Expected<gait::GaitCycles> cycles = gait::FindGaitCyclesOrWholeClip(clip, options.reference.cycle);
  if (!cycles) return std::move(cycles).take_error();
  return Judged(MeasureClip(humanoid, m, clip, *cycles, options), options);
}

Expected<CheckResult> CheckReference(const Humanoid& humanoid, const mjModel* m, const Reference& reference,
                                     const CheckOptions& options) {
  return Judged(MeasureReference(humanoid, m, reference, options), options);
}

}  // namespace gaitspace::physics
