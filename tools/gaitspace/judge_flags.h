// The judging flags `check` and `sweep` share (issue 15): each flag is defined once here and
// registered by each command where its help lists it; ToOptions turns them into the one
// controllers::JudgeOptions the pipeline (controllers/subject.h) takes, and a sweep records
// them in its CSV's metadata line (experiments::SetJudgeFields) so that a row's key with these flags reproduces its
// verdict through `check`.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "controllers/subject.h"
#include "gaitspace/base/expected.h"

namespace gaitspace::cli {

struct JudgeFlags {
  static constexpr double kDefaultMassKg = 70.0;  // physics::HumanoidOptions' default
  int cycles = 10;
  double mass = kDefaultMassKg;
  std::string thresholds;  // a TOML file over the defaults, or empty
  std::string feet = "clean";
  std::string controller = "whole_body";
  std::string assist = "on";
  std::string contact_law = "mujoco";
  int segment = 0;   // clips: the K-th walking segment (0: the rule's)
  double speed = 0;  // clips walking in place: their speed (0: the stance feet's)

  void AddCycles(CLI::App* app, const std::string& help);
  void AddMass(CLI::App* app);
  void AddThresholds(CLI::App* app);
  void AddFeet(CLI::App* app);
  // `names`: the controllers the command offers ("none" among them).
  void AddController(CLI::App* app, const std::vector<std::string>& names, const std::string& help);
  void AddAssist(CLI::App* app);
  void AddContactLaw(CLI::App* app);

  // True when the forward tier runs the default tracker or none (what a sweep offers).
  bool DefaultTrackerOrNone() const;
  // The options these flags ask for: the forward tier (none, or the controller with its assist
  // and contact law), the thresholds for it (DefaultThresholdsFor, then the file's), mass,
  // strides, feet, a clip's segment and speed. Errors: the thresholds file's, invalid options.
  Expected<controllers::JudgeOptions> ToOptions() const;
};

}  // namespace gaitspace::cli
