#include "judge_flags.h"

#include "controllers/forward_check.h"
#include "gaitspace/physics/verdict.h"

namespace gaitspace::cli {

void JudgeFlags::AddCycles(CLI::App* app, const std::string& help) {
  app->add_option("--cycles", cycles, help)->capture_default_str()->check(CLI::Range(1, 100000));
}

void JudgeFlags::AddMass(CLI::App* app) {
  app->add_option("--mass", mass, "Total body mass, kg")->capture_default_str()->check(CLI::Range(1.0, 1000.0));
}

void JudgeFlags::AddThresholds(CLI::App* app) {
  app->add_option("--thresholds", thresholds, "TOML file overriding the verdict's thresholds");
}

void JudgeFlags::AddFeet(CLI::App* app) {
  app->add_option("--feet", feet,
                  "Gait sets: 'clean' plants the blend's feet by leg IK before judging (as an engine would), "
                  "'raw' judges the blend's own feet")
      ->capture_default_str()
      ->check(CLI::IsMember({"clean", "raw"}));
}

void JudgeFlags::AddController(CLI::App* app, const std::vector<std::string>& names, const std::string& help) {
  app->add_option("--controller", controller, help)->capture_default_str()->check(CLI::IsMember(names));
}

void JudgeFlags::AddAssist(CLI::App* app) {
  app->add_option("--assist", assist,
                  "whole_body, balance_feedback: apply the root residual (on) or not (off: survival is the metric)")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
}

void JudgeFlags::AddContactLaw(CLI::App* app) {
  app->add_option("--contact-law", contact_law,
                  "whole_body, balance_feedback: plan contacts with MuJoCo's own soft-contact law, so that MuJoCo "
                  "simulates what was planned ('mujoco'), or as held still, the first version ('hold'; see "
                  "docs/contact_law.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"hold", "mujoco"}));
}

bool JudgeFlags::DefaultTrackerOrNone() const {
  return (controller == "none" || controller == "whole_body") && assist == "on" && contact_law == "mujoco";
}

Expected<controllers::JudgeOptions> JudgeFlags::ToOptions() const {
  controllers::JudgeOptions o;
  o.forward.reset();
  if (controller != "none") {
    if (!controllers::FindController(controller)) return Error{"--controller: unknown controller '" + controller + "'"};
    o.forward.emplace();
    o.forward->controller = controller;
    o.forward->assist = assist == "on";
    if (contact_law == "hold") o.forward->whole_body = controllers::WholeBodyOptions::Hold();
  }
  o.check.humanoid.total_mass_kg = mass;
  o.check.reference.cycles = cycles;
  o.check.reference.cycle.segment_index = segment;
  if (speed > 0) o.check.reference.cycle.speed_mps = speed;
  if (feet == "raw") o.check.contact_cleanup.reset();
  o.check.thresholds = controllers::DefaultThresholdsFor(o.forward);
  if (!thresholds.empty()) {
    Expected<physics::ThresholdTable> t = physics::ReadThresholds(thresholds, o.check.thresholds);
    if (!t) return std::move(t).take_error();
    o.check.thresholds = std::move(t).value();
  }
  if (std::string why; !o.IsValid(&why)) return Error{why};
  return o;
}

}  // namespace gaitspace::cli
