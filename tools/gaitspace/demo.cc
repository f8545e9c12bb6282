// gaitspace demo: the main job on the shipped default (the procedural walker's styles):
//  1. synthesise every preset walk, write it as BVH and read it back; check that the stride
//     period the library estimates matches the walker's ground truth;
//  2. fit a gait model to each walk into one gait set;
//  3. blend and extrapolate a few weight sets and write each blend as BVH;
//  4. judge every walk and every blend with the physics check (kinematic, inverse-dynamics and
//     forward tiers, as `check`): the walker's own walks must be plausible, the blends' verdicts
//     are reported.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli_util.h"
#include "commands.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/gait/gait_sampling.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/gait/stride_period.h"
#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/motion/procedural_walker.h"
#include "controllers/subject.h"

namespace gaitspace::cli {

namespace {

struct DemoArgs {
  std::string out_dir = "out/demo";
};

int RunDemo(const DemoArgs& args) {
  std::error_code ec;
  std::filesystem::create_directories(args.out_dir, ec);
  if (ec) return Fail(args.out_dir + ": cannot create directory: " + ec.message());
  std::printf("gaitspace demo (files in %s)\n\n1. procedural walks -> BVH -> read back\n", args.out_dir.c_str());
  std::printf("%-8s %8s %8s %8s %10s %8s %7s\n", "style", "speed", "period", "est.", "period err", "height", "units");
  int failures = 0;
  gait::GaitSet set;
  std::vector<std::pair<std::string, gait::GaitFitSummary>> fits;
  for (const std::string& name : motion::WalkStyleNames()) {
    motion::WalkOptions options;
    options.style = *motion::WalkStyleByName(name);
    Expected<motion::Motion> walk = motion::SynthesizeWalk(options);
    if (!walk) return Fail(name + ": " + walk.error());
    const std::string path = args.out_dir + "/walk_" + name + ".bvh";
    if (Status st = motion::WriteMotion(path, *walk); !st) return Fail(st.error());
    Expected<motion::Motion> back = motion::ReadMotion(path);
    if (!back) return Fail(back.error());
    const double truth = motion::StridePeriod(options.style);
    const Expected<gait::StridePeriod> est = gait::EstimateStridePeriod(*back);
    const motion::BodyMeasures body = motion::MeasureBody({back->skeleton, back->clip}, back->X_WS());
    const double err = est ? std::abs(est->period_s - truth) / truth : NAN;
    if (!est || err > 0.01) ++failures;
    std::printf("%-8s %6.2f/s %7.3fs %7.3fs %9.2f%% %7.2fm %4s/%s\n", name.c_str(), options.style.speed_mps, truth,
                est ? est->period_s : NAN, 100.0 * err, body.standing_height,
                std::string(motion::LengthUnitName(back->source.unit)).c_str(),
                std::string(motion::UpAxisName(back->source.up)).c_str());

    gait::GaitFitOptions fo;
    fo.name = name;
    fo.space = set.space;
    fo.num_components = kDefaultPcs;
    fo.harmonics = kDefaultHarmonics;
    gait::GaitFitSummary summary;
    Expected<gait::GaitModel> model = gait::FitGait(*back, fo, &summary);
    if (!model) return Fail(path + ": " + model.error());
    if (Status st = set.Add(std::move(model).value(), summary); !st) return Fail(st.error());
    fits.emplace_back(name, summary);
  }

  const std::string set_path = args.out_dir + "/walks.json";
  if (Status st = gait::WriteGaitSet(set_path, set); !st) return Fail(st.error());
  std::printf("\n2. gait models (%d PCs, harmonics 1..%d, as `fit`) -> %s\n", kDefaultPcs, kDefaultHarmonics,
              set_path.c_str());
  for (const auto& [name, s] : fits) std::printf("%-8s %s\n", name.c_str(), s.BriefReport().c_str());

  // Every walk and blend is judged as `check` judges it (the default tracker), on 4 strides.
  controllers::JudgeOptions judge;
  judge.check.reference.cycles = 4;
  Expected<controllers::Subject> blends_subject = controllers::Subject::FromSet(set, judge, set_path);
  if (!blends_subject) return Fail(blends_subject.error());

  std::printf("\n3. blends and extrapolations -> BVH\n");
  const std::vector<std::pair<std::string, std::string>> blends = {
      {"average", ""},
      {"normal_tired", "normal=0.5,tired=0.5"},
      {"brisk_proud", "brisk=0.5,proud=0.5"},
      {"proud_x1.5", "proud=1.5"},
      {"tired_x2", "tired=2"},
      {"anti_tired", "normal=1.5,tired=-0.5"},
  };
  std::printf("%-13s %-24s %8s %8s %8s\n", "blend", "weights", "period", "speed", "stride");
  std::vector<std::pair<std::string, std::vector<double>>> judged;
  for (const auto& [label, text] : blends) {
    Expected<std::vector<double>> w = blends_subject->ParseWeights(text);
    if (!w) return Fail(label + ": " + w.error());
    Expected<gait::PostureSeries> blend = blends_subject->Blend(*w);
    if (!blend) return Fail(label + ": " + blend.error());
    Expected<motion::Motion> m = gait::SampleGait(*blend, *set.space, {});
    if (!m) return Fail(label + ": " + m.error());
    const std::string path = args.out_dir + "/blend_" + label + ".bvh";
    if (Status st = motion::WriteMotion(path, *m); !st) return Fail(st.error());
    std::printf("%-13s %-24s %7.3fs %6.2f/s %7.2fm\n", label.c_str(), text.empty() ? "(all 0)" : text.c_str(),
                blend->period_s(), blend->speed_mps, blend->stride_length_m());
    judged.emplace_back(label, *w);
  }

  std::printf("\n4. physics check (kinematic, inverse-dynamics and forward tiers, 70 kg humanoid from the rig; blends' "
              "feet cleaned)\n");
  std::printf("%-13s %-12s %9s %9s %8s %8s %8s %9s  %s\n", "motion", "verdict", "residual", "res. p95", "slide", "skate",
              "penetr.", "assist", "reasons");
  auto report = [](const std::string& label, const physics::CheckResult& r) {
    std::string reasons;
    for (const std::string& why : r.verdict.reasons) reasons += (reasons.empty() ? "" : "; ") + why;
    if (!reasons.empty()) reasons = "  " + reasons;
    std::printf("%-13s %-12s %7.3fbw %7.3fbw %6.3f/m %6.3f/m %6.1fcm %7.3fbw%s\n", label.c_str(),
                std::string(physics::VerdictName(r.verdict.kind)).c_str(), *r.metrics.Get("id_residual_mean_bw"),
                *r.metrics.Get("id_residual_p95_bw"), *r.metrics.Get("id_loaded_slide_m_per_m"),
                *r.metrics.Get("skate_m_per_m"), 100 * *r.metrics.Get("penetration_m"),
                r.metrics.Get("assist_force_mean_bw").value_or(NAN), reasons.c_str());
  };
  int implausible_walks = 0;
  for (const std::string& name : motion::WalkStyleNames()) {
    Expected<motion::Motion> walk = motion::ReadMotion(args.out_dir + "/walk_" + name + ".bvh");
    if (!walk) return Fail(walk.error());
    Expected<controllers::Subject> subject = controllers::Subject::FromClip(std::move(walk).value(), judge, name);
    if (!subject) return Fail(subject.error());
    Expected<physics::CheckResult> r = subject->Check({});
    if (!r) return Fail(name + ": " + r.error());
    report("walk_" + name, *r);
    if (!r->verdict.plausible()) ++implausible_walks;
  }
  for (const auto& [label, weights] : judged) {
    Expected<physics::CheckResult> r = blends_subject->Check(weights);
    if (!r) return Fail(label + ": " + r.error());
    report(label, *r);
  }
  if (implausible_walks > 0) {
    std::printf("\ndemo FAILED: %d of the walker's own walks judged implausible\n", implausible_walks);
    return 1;
  }
  std::printf("\n%s\n", failures == 0 ? "demo ok: every stride period recovered within 1%, every walk plausible"
                                      : "demo FAILED: some stride periods were missed");
  return failures == 0 ? kExitOk : 1;
}

}  // namespace

void RegisterDemo(CLI::App& app, Runner* run) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* sub = app.add_subcommand("demo", "Run the main job on the shipped default walks: synthesise, fit, blend");
  sub->add_option("-o,--out-dir", args->out_dir, "Folder for the demo's output")->capture_default_str();
  sub->callback([args, run] { *run = [args] { return RunDemo(*args); }; });
}

}  // namespace gaitspace::cli
