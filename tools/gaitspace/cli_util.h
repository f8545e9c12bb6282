// Small helpers shared by the subcommands: option validators and error reporting.
#pragma once

#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "gaitspace/motion/conventions.h"

namespace gaitspace::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitSomeFailed = 1;  // DESIGN §5: "implausible" (check) or "some failed"
inline constexpr int kExitBadInput = 2;

// The gait form `fit` and `demo` use: 8 PCs, harmonics 1..3. Not the paper's (4 PCs, sines
// 1,1,2,2): its stance feet slide too far for even its input gaits to be judged physically
// plausible (README, docs/calibration.md).
inline constexpr int kDefaultPcs = 8;
inline constexpr int kDefaultHarmonics = 3;
// `fit`'s form for a run (flight seen in its contacts, gait_cycles.h IsRun): a flight's
// parabola and landing need the step's higher harmonics (stride harmonics 2, 4, 6, 8); the
// walker's run fitted 8 x 3 is implausible (0.22 bw), 16 x 8 plausible (0.07 bw).
inline constexpr int kRunPcs = 16;
inline constexpr int kRunHarmonics = 8;

// Prints a one-line error and returns the bad-input exit code.
inline int Fail(const std::string& message) {
  std::cerr << "gaitspace: " << message << "\n";
  return kExitBadInput;
}

// --units / --up options that override detection when given.
struct ConventionFlags {
  std::string units;  // empty: detect
  std::string up;     // empty: detect

  void Add(CLI::App* app, const std::string& what = "input");
  // Converts the flags; an unknown name gives an error message.
  bool ToOptions(motion::ConventionOptions* options, std::string* error) const;
};

}  // namespace gaitspace::cli
