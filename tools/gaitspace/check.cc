// gaitspace check (CLIP.bvh | SET.json --weights NAME=W,...): is this walk physically
// plausible? Prints the verdict, its reasons and every metric; exit 0 plausible, 1 implausible
// or unstable, 2 bad input.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "commands.h"
#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/motion/bvh_writer.h"
#include "controllers/forward_check.h"
#include "controllers/whole_body_controller.h"
#include "gaitspace/physics/check.h"

namespace gaitspace::cli {

namespace {

constexpr int kExitImplausible = 1;

struct CheckArgs {
  std::string input;
  std::string weights;
  std::string thresholds;
  std::string trace;
  int cycles = 10;
  double mass = 70.0;
  bool json = false;
  bool print_thresholds = false;
  std::string feet = "clean";
  std::string controller = "whole_body";
  std::string presets, junit;
  std::string assist = "on";
  std::string contact_law = "mujoco";
  ConventionFlags conventions;
  int segment = 0;   // clips: the K-th walking segment (0: the rule's)
  double speed = 0;  // clips walking in place: their speed (0: the stance feet's)
};

bool IsJson(const std::string& path) { return std::filesystem::path(path).extension() == ".json"; }

// The floor and the soles the verdict stood the humanoid on: per foot the frame its soles were
// fitted in (of the clip or the gait's samples), heel to toe, and each box (m).
nlohmann::json BodyJson(const physics::Humanoid& h) {
  nlohmann::json feet = nlohmann::json::array();
  for (size_t k = 0; k < 2; ++k) {
    nlohmann::json boxes = nlohmann::json::array();
    for (const physics::SoleBox& b : h.feet[k].boxes) {
      boxes.push_back({{"joint", h.skeleton.joint(b.joint).name},
                       {"length_m", 2.0 * b.half_size.x()},
                       {"width_m", 2.0 * b.half_size.y()},
                       {"height_m", 2.0 * b.half_size.z()}});
    }
    feet.push_back({{"side", k == 0 ? "left" : "right"},
                    {"stance_frame", h.feet[k].stance_frame},
                    {"footprint_m", h.feet[k].footprint_m},
                    {"boxes", boxes}});
  }
  return {{"floor_m", h.floor_height_m}, {"mass_kg", h.total_mass_kg}, {"feet", feet}};
}

Status WriteTrace(const std::string& path, const physics::CheckResult& r) {
  std::string text = "time_s,contacts,sliding,id_residual_fx,id_residual_fy,id_residual_fz,contact_fx,contact_fy,contact_fz,"
                     "max_joint_torque_nm\n";
  char buf[256];
  for (const physics::InverseDynamicsFrame& f : r.inverse_dynamics.frames) {
    std::snprintf(buf, sizeof buf, "%.6f,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", f.time_s, f.contacts, f.sliding,
                  f.residual_force.x(), f.residual_force.y(), f.residual_force.z(), f.contact_force.x(),
                  f.contact_force.y(), f.contact_force.z(), f.max_joint_torque_nm);
    text += buf;
  }
  return motion::WriteTextFile(path, text);
}

Status WriteForwardTrace(const std::string& path, const std::vector<controllers::TraceRow>& rows) {
  std::string text = "time_s,root_x,root_y,root_z,com_x,com_y,com_z,contacts,contact_normal_force_n,assist_fx,"
                     "assist_fy,assist_fz,assist_tx,assist_ty,assist_tz,max_abs_torque_nm,saturated_dofs,"
                     "lowest_sole_left_m,lowest_sole_right_m\n";
  char buf[512];
  for (const controllers::TraceRow& r : rows) {
    std::snprintf(buf, sizeof buf,
                  "%.6f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%.6g,%.6g\n",
                  r.time_s, r.p_WRoot.x(), r.p_WRoot.y(), r.p_WRoot.z(), r.p_WCom.x(), r.p_WCom.y(), r.p_WCom.z(),
                  r.contacts, r.contact_normal_force_n, r.assist_force.x(), r.assist_force.y(), r.assist_force.z(),
                  r.assist_torque.x(), r.assist_torque.y(), r.assist_torque.z(), r.max_abs_torque_nm, r.saturated,
                  r.lowest_sole_m[0], r.lowest_sole_m[1]);
    text += buf;
  }
  return motion::WriteTextFile(path, text);
}

void PrintText(const std::string& what, const physics::CheckResult& r, const physics::ThresholdTable& thresholds) {
  std::printf("%s: %s\n", what.c_str(), std::string(physics::VerdictName(r.verdict.kind)).c_str());
  for (const std::string& why : r.verdict.reasons) std::printf("  reason: %s\n", why.c_str());
  if (r.cleanup) std::printf("feet clean-up: %s\n", r.cleanup->BriefReport().c_str());
  std::string tier;
  for (const auto& [name, value] : r.metrics.Values()) {
    const physics::MetricInfo* info = physics::FindMetric(name);
    if (std::string(physics::TierName(info->tier)) != tier) {
      tier = physics::TierName(info->tier);
      std::printf("%s (%.1f s of reference)\n", tier.c_str(), r.reference_duration_s);
    }
    std::string bound;
    if (const physics::Threshold* t = thresholds.Find(name)) {
      char buf[96];
      if (t->min && t->max) {
        std::snprintf(buf, sizeof buf, "[%.4g, %.4g]", *t->min, *t->max);
      } else if (t->max) {
        std::snprintf(buf, sizeof buf, "<= %.4g", *t->max);
      } else if (t->min) {
        std::snprintf(buf, sizeof buf, ">= %.4g", *t->min);
      } else {
        buf[0] = 0;
      }
      bound = buf;
    }
    std::printf("  %-26s %10.4g %-7s %s\n", name.c_str(), value, std::string(info->unit).c_str(), bound.c_str());
  }
}

int RunCheck(const CheckArgs& args) {
  // Named presets (users' CI) are a sweep over the presets: the same command, spelled as check.
  if (!args.presets.empty() || !args.junit.empty()) {
    if (args.presets.empty()) return Fail("--junit needs --presets (one test case per preset)");
    if (!args.weights.empty()) return Fail("--presets and --weights exclude each other");
    if (args.controller != "none" && args.controller != "whole_body") {
      return Fail("--presets judges with the default tracker or none (--controller whole_body or none)");
    }
    if (args.assist != "on" || args.contact_law != "mujoco") return Fail("--presets judges with the default tracker (no --assist or --contact-law)");
    std::vector<std::string> sweep = {"sweep", args.input, "--presets", args.presets, "--cycles",
                                      std::to_string(args.cycles), "--controller", args.controller, "--quiet"};
    if (!args.junit.empty()) sweep.insert(sweep.end(), {"--junit", args.junit});
    if (!args.thresholds.empty()) sweep.insert(sweep.end(), {"--thresholds", args.thresholds});
    return RunCommandLine(sweep);
  }
  std::optional<controllers::ForwardOptions> forward;
  if (args.controller != "none") {
    forward.emplace();
    forward->controller = *controllers::ParseControllerKind(args.controller);  // checked by the parser
    forward->assist = args.assist == "on";
    if (args.contact_law == "hold") forward->whole_body = controllers::WholeBodyOptions::Hold();
  }
  physics::CheckOptions options;
  options.humanoid.total_mass_kg = args.mass;
  options.reference.cycles = args.cycles;
  options.keep_reference = forward.has_value();
  options.thresholds = controllers::DefaultThresholdsFor(forward);
  if (args.feet == "raw") options.contact_cleanup.reset();
  if (!args.thresholds.empty()) {
    Expected<physics::ThresholdTable> t = physics::ReadThresholds(args.thresholds, options.thresholds);
    if (!t) return Fail(t.error());
    options.thresholds = std::move(t).value();
  }
  if (args.print_thresholds) {
    std::cout << physics::FormatThresholds(options.thresholds);
    return kExitOk;
  }
  if (args.input.empty()) return Fail("check: give CLIP.bvh, or SET.json with --weights");
  std::string why;
  if (!options.IsValid(&why)) return Fail(why);

  Expected<physics::CheckResult> result = Error{""};
  Expected<physics::Humanoid> humanoid = Error{""};
  Expected<physics::MjModelPtr> model = Error{""};
  std::string what = args.input;
  if (IsJson(args.input)) {
    if (args.weights.empty()) return Fail(args.input + ": a gait set needs --weights NAME=W,...");
    if (args.segment > 0 || args.speed > 0) return Fail("--segment and --speed apply to a clip (CLIP.bvh), not to a gait set");
    Expected<gait::GaitSet> set = gait::ReadGaitSet(args.input);
    if (!set) return Fail(set.error());
    Expected<std::vector<gait::GaitWeight>> weights = gait::ParseWeights(args.weights);
    if (!weights) return Fail(weights.error());
    Expected<gait::PostureSeries> blend = gait::BlendGaits(*set, *weights);
    if (!blend) return Fail(args.input + ": " + blend.error());
    humanoid = physics::BuildSetHumanoid(*set, options.humanoid);
    if (!humanoid) return Fail(args.input + ": humanoid: " + humanoid.error());
    model = physics::LoadModel(*humanoid);
    if (!model) return Fail(args.input + ": " + model.error());
    result = physics::CheckGait(*humanoid, model->get(), *blend, *set->space, options);
    what += " " + args.weights;
  } else {
    if (!args.weights.empty()) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(args.input, ec)) {
        return Fail(args.input + ": not a file (--weights needs a gait set, SET.json)");
      }
      return Fail(args.input + ": --weights applies to a gait set (SET.json), not to a clip");
    }
    motion::ConventionOptions conv;
    if (!args.conventions.ToOptions(&conv, &why)) return Fail(why);
    Expected<motion::Motion> clip = motion::ReadMotion(args.input, conv);
    if (!clip) return Fail(clip.error());
    options.reference.cycle.segment_index = args.segment;
    if (args.speed > 0) options.reference.cycle.speed_mps = args.speed;
    humanoid = physics::BuildClipHumanoid(*clip, options.humanoid, options.reference.cycle);
    if (!humanoid) return Fail(args.input + ": humanoid: " + humanoid.error());
    model = physics::LoadModel(*humanoid);
    if (!model) return Fail(args.input + ": " + model.error());
    result = physics::CheckClip(*humanoid, model->get(), *clip, options);
  }
  if (!result) return Fail(args.input + ": " + result.error());
  if (result->gait_rule.starts_with("no gait")) std::fprintf(stderr, "note: %s: %s\n", args.input.c_str(), result->gait_rule.c_str());
  std::vector<controllers::TraceRow> forward_trace;
  result = controllers::WithForwardTier(*humanoid, model->get(), forward, options.thresholds, std::move(result),
                                        args.trace.empty() ? nullptr : &forward_trace);
  if (!result) return Fail(args.input + ": " + result.error());
  if (!args.trace.empty()) {
    Status st = forward ? WriteForwardTrace(args.trace, forward_trace) : WriteTrace(args.trace, *result);
    if (!st) return Fail(st.error());
  }
  if (args.json) {
    nlohmann::json metrics = nlohmann::json::object();
    for (const auto& [name, value] : result->metrics.Values()) metrics[name] = value;
    nlohmann::json j = {{"input", args.input},
                        {"plausible", result->verdict.plausible()},
                        {"verdict", std::string(physics::VerdictName(result->verdict.kind))},
                        {"reasons", result->verdict.reasons},
                        {"tiers", result->tiers_run},
                        {"metrics", metrics}};
    if (!args.weights.empty()) j["weights"] = args.weights;
    j["body"] = BodyJson(*humanoid);
    if (!result->gait_rule.empty()) j["gait_rule"] = result->gait_rule;
    std::cout << j.dump(2) << "\n";
  } else {
    PrintText(what, *result, options.thresholds);
  }
  return result->verdict.plausible() ? kExitOk : kExitImplausible;
}

}  // namespace

void RegisterCheck(CLI::App& app, Runner* run) {
  auto a = std::make_shared<CheckArgs>();
  CLI::App* sub = app.add_subcommand("check", "Judge a clip or a blend for physical plausibility (exit 0 plausible, 1 not)");
  sub->add_option("input", a->input, "CLIP.bvh, or SET.json with --weights");
  sub->add_option("--weights", a->weights, "NAME=W,... for a gait set (missing gaits weigh 0)");
  sub->add_option("--cycles", a->cycles, "Strides of the reference (a clip gives at most its steady segment)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  sub->add_option("--segment", a->segment, "Clips: judge the K-th walking segment found (`info` lists them; default: the most strides)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--speed", a->speed, "Clips that walk in place: their walking speed, m/s (default: from the stance feet)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--mass", a->mass, "Total body mass, kg")->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  sub->add_option("--thresholds", a->thresholds, "TOML file overriding the verdict's thresholds");
  sub->add_option("--trace", a->trace,
                  "Write detail as CSV: per simulation step of the forward tier (root, CoM, contacts, contact force, "
                  "assist, torques, sole heights), or with --controller none per reference frame (contacts, residual, "
                  "forces, torques)");
  sub->add_option("--feet", a->feet,
                  "Gait sets: 'clean' plants the blend's feet by leg IK before judging (as an engine would), "
                  "'raw' judges the blend's own feet")
      ->capture_default_str()
      ->check(CLI::IsMember({"clean", "raw"}));
  sub->add_option("--controller", a->controller,
                  "The forward tier's controller: whole_body (the default tracker; its assist and falls are judged), "
                  "none (no forward tier: faster, judged on the kinematic and inverse-dynamics tiers), or, reported "
                  "and judged only by a --thresholds table that bounds forward metrics: pd, stable_pd, root_assist, "
                  "root_torque_assist, balance_feedback (SIMBICON-style foot placement around whole_body); "
                  "--assist off and --contact-law hold are reported the same way")
      ->capture_default_str()
      ->check(CLI::IsMember(
          {"none", "whole_body", "pd", "stable_pd", "root_assist", "root_torque_assist", "balance_feedback"}));
  sub->add_option("--assist", a->assist,
                  "whole_body, balance_feedback: apply the root residual (on) or not (off: survival is the metric)")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  sub->add_option("--contact-law", a->contact_law,
                  "whole_body, balance_feedback: plan contacts with MuJoCo's own soft-contact law, so that MuJoCo "
                  "simulates what was planned ('mujoco'), or as held still, the first version ('hold'; see "
                  "docs/contact_law.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"hold", "mujoco"}));
  sub->add_option("--presets", a->presets,
                  "SET.json only: judge the named weight presets of PRESETS.toml (as `sweep --presets`)");
  sub->add_option("--junit", a->junit, "With --presets: write JUnit XML, one test case per preset");
  sub->add_flag("--json", a->json, "Print the verdict and metrics as JSON");
  sub->add_flag("--print-thresholds", a->print_thresholds, "Print the thresholds in force (TOML) and exit");
  a->conventions.Add(sub);
  sub->callback([a, run] { *run = [a] { return RunCheck(*a); }; });
}

}  // namespace gaitspace::cli
