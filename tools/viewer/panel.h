// Panel: the viewer's Dear ImGui window: one slider per gait weight and "reset to average",
// play / pause / step and speed, the mode, overlay toggles, BVH export, and the verdict of the
// current weights with its reasons and main metrics. It edits ViewerState only.
#pragma once

#include <optional>
#include <string>

#include "verdict_worker.h"
#include "viewer_state.h"

namespace gaitspace::viewer {

struct PanelInfo {
  double time_s = 0;
  double fps = 0;                 // display frame rate
  std::string physics_status;     // WalkSimulation::PhysicsStatus
  std::string note;               // e.g. feet not cleaned
  bool physics_available = true;  // false: the physics modes are disabled
  std::optional<VerdictView> verdict;
  bool verdict_busy = false;
  bool verdict_current = false;   // the verdict is of the weights shown
  std::string crowd;              // the crowd's size, blends and timings; empty: no crowd
};

void DrawPanel(ViewerState& state, const PanelInfo& info);

}  // namespace gaitspace::viewer
