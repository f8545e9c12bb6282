// Every controller the forward tier can run, by name (issue 15: a registry instead of switches).
//
// An entry is {name, help, make}: `make` builds the controller from the forward options (the
// gains of the controllers that have tunable ones live there; a controller without them takes
// its own defaults). The names are what `check --controller`, the experiments' configs and the
// renderer accept, in this order; `help` (may be empty) follows the name in --controller's help.
// A new controller is its own .h/.cc, one line in controller_registry.cc and its test.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "controllers/controller.h"

namespace gaitspace::controllers {

struct ForwardOptions;  // forward_metrics.h

struct ControllerEntry {
  std::string_view name;
  std::string_view help;
  std::unique_ptr<Controller> (*make)(const ForwardOptions& options);
};

// The default tracker (the calibrated one, forward_check.h): "whole_body".
inline constexpr std::string_view kDefaultController = "whole_body";

std::span<const ControllerEntry> ControllerRegistry();
// The entry of that name, or null.
const ControllerEntry* FindController(std::string_view name);
// The registry's names, in its order.
std::vector<std::string> ControllerNames();

}  // namespace gaitspace::controllers
