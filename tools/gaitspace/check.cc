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
#include "controllers/controller_registry.h"
#include "controllers/subject.h"
#include "gaitspace/motion/bvh_writer.h"
#include "judge_flags.h"

namespace gaitspace::cli {

namespace {

constexpr int kExitImplausible = 1;

struct CheckArgs {
  std::string input;
  std::string weights;
  std::string trace;
  bool json = false;
  bool print_thresholds = false;
  std::string presets, junit;
  JudgeFlags judge;
  ConventionFlags conventions;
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
  return base::WriteTextFile(path, text);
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
  return base::WriteTextFile(path, text);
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
  const JudgeFlags& judge = args.judge;
  // Named presets (users' CI) are a sweep over the presets: the same command, spelled as check.
  if (!args.presets.empty() || !args.junit.empty()) {
    if (args.presets.empty()) return Fail("--junit needs --presets (one test case per preset)");
    if (!args.weights.empty()) return Fail("--presets and --weights exclude each other");
    if (judge.controller != "none" && judge.controller != "whole_body") {
      return Fail("--presets judges with the default tracker or none (--controller whole_body or none)");
    }
    if (!judge.DefaultTrackerOrNone()) return Fail("--presets judges with the default tracker (no --assist or --contact-law)");
    std::vector<std::string> sweep = {"sweep", args.input, "--presets", args.presets, "--cycles",
                                      std::to_string(judge.cycles), "--controller", judge.controller, "--quiet"};
    if (!args.junit.empty()) sweep.insert(sweep.end(), {"--junit", args.junit});
    if (!judge.thresholds.empty()) sweep.insert(sweep.end(), {"--thresholds", judge.thresholds});
    if (judge.mass != JudgeFlags::kDefaultMassKg) sweep.insert(sweep.end(), {"--mass", std::to_string(judge.mass)});
    if (judge.feet != "clean") sweep.insert(sweep.end(), {"--feet", judge.feet});
    return RunCommandLine(sweep);
  }
  Expected<controllers::JudgeOptions> options = judge.ToOptions();
  if (!options) return Fail(options.error());
  if (args.print_thresholds) {
    std::cout << physics::FormatThresholds(options->check.thresholds);
    return kExitOk;
  }
  if (args.input.empty()) return Fail("check: give CLIP.bvh, or SET.json with --weights");
  const bool set_input = IsJson(args.input);
  if (set_input) {
    if (args.weights.empty()) return Fail(args.input + ": a gait set needs --weights NAME=W,...");
    if (judge.segment > 0 || judge.speed > 0) return Fail("--segment and --speed apply to a clip (CLIP.bvh), not to a gait set");
  } else if (!args.weights.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(args.input, ec)) {
      return Fail(args.input + ": not a file (--weights needs a gait set, SET.json)");
    }
    return Fail(args.input + ": --weights applies to a gait set (SET.json), not to a clip");
  }
  motion::ConventionOptions conv;
  if (std::string why; !args.conventions.ToOptions(&conv, &why)) return Fail(why);
  Expected<controllers::Subject> subject = controllers::Subject::Load(args.input, *options, conv);
  if (!subject) return Fail(subject.error());
  Expected<std::vector<double>> weights = subject->ParseWeights(args.weights);
  if (!weights) return Fail(weights.error());
  std::vector<controllers::TraceRow> forward_trace;
  Expected<physics::CheckResult> result = subject->Check(*weights, args.trace.empty() ? nullptr : &forward_trace);
  if (!result) return Fail(args.input + ": " + result.error());
  if (result->gait_rule.starts_with("no gait")) std::fprintf(stderr, "note: %s: %s\n", args.input.c_str(), result->gait_rule.c_str());
  const std::string what = set_input ? args.input + " " + args.weights : args.input;
  const physics::Humanoid* humanoid = &subject->humanoid();
  if (!args.trace.empty()) {
    Status st = options->forward ? WriteForwardTrace(args.trace, forward_trace) : WriteTrace(args.trace, *result);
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
    PrintText(what, *result, options->check.thresholds);
  }
  return result->verdict.plausible() ? kExitOk : kExitImplausible;
}

// --controller's help: the default tracker and none are judged, the registry's others reported.
std::string ControllerHelp() {
  std::string others;
  for (const controllers::ControllerEntry& e : controllers::ControllerRegistry()) {
    if (e.name == controllers::kDefaultController) continue;
    others += (others.empty() ? "" : ", ") + std::string(e.name);
    if (!e.help.empty()) others += " (" + std::string(e.help) + ")";
  }
  return "The forward tier's controller: whole_body (the default tracker; its assist and falls are judged), none (no "
         "forward tier: faster, judged on the kinematic and inverse-dynamics tiers), or, reported and judged only by "
         "a --thresholds table that bounds forward metrics: " +
         others + "; --assist off and --contact-law hold are reported the same way";
}

}  // namespace

void RegisterCheck(CLI::App& app, Runner* run) {
  auto a = std::make_shared<CheckArgs>();
  CLI::App* sub = app.add_subcommand("check", "Judge a clip or a blend for physical plausibility (exit 0 plausible, 1 not)");
  sub->add_option("input", a->input, "CLIP.bvh, or SET.json with --weights");
  sub->add_option("--weights", a->weights, "NAME=W,... for a gait set (missing gaits weigh 0)");
  a->judge.AddCycles(sub, "Strides of the reference (a clip gives at most its steady segment)");
  sub->add_option("--segment", a->judge.segment, "Clips: judge the K-th walking segment found (`info` lists them; default: the most strides)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--speed", a->judge.speed, "Clips that walk in place: their walking speed, m/s (default: from the stance feet)")
      ->check(CLI::PositiveNumber);
  a->judge.AddMass(sub);
  a->judge.AddThresholds(sub);
  sub->add_option("--trace", a->trace,
                  "Write detail as CSV: per simulation step of the forward tier (root, CoM, contacts, contact force, "
                  "assist, torques, sole heights), or with --controller none per reference frame (contacts, residual, "
                  "forces, torques)");
  a->judge.AddFeet(sub);
  std::vector<std::string> controller_names = {"none"};
  for (const std::string& n : controllers::ControllerNames()) controller_names.push_back(n);
  a->judge.AddController(sub, controller_names, ControllerHelp());
  a->judge.AddAssist(sub);
  a->judge.AddContactLaw(sub);
  sub->add_option("--presets", a->presets,
                  "SET.json only: judge the named weight presets of PRESETS.toml (as `sweep --presets`)");
  sub->add_option("--junit", a->junit, "With --presets: write JUnit XML, one test case per preset");
  sub->add_flag("--json", a->json, "Print the verdict and metrics as JSON");
  sub->add_flag("--print-thresholds", a->print_thresholds, "Print the thresholds in force (TOML) and exit");
  a->conventions.Add(sub);
  sub->callback([a, run] { *run = [a] { return RunCheck(*a); }; });
}

}  // namespace gaitspace::cli
