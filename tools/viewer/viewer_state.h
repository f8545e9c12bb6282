// ViewerState: everything the viewer's user controls, as plain data. The panel and the input
// handlers edit it; the App reads it once per frame and acts on the changes.
#pragma once

#include <string>
#include <vector>

#include "gaitspace/render/walk_scene.h"

namespace gaitspace::viewer {

enum class ViewMode : int { kKinematic = 0, kPhysics = 1, kBoth = 2 };

inline constexpr double kWeightMin = -2.0;  // slider range (issue 6: at least -2..3)
inline constexpr double kWeightMax = 3.0;

struct ViewerState {
  std::vector<std::string> gait_names;  // (gaits of the set), empty for a clip
  std::vector<double> weights;          // (gait_names.size())
  ViewMode mode = ViewMode::kKinematic;
  bool playing = true;
  bool step_once = false;   // advance one display step while paused
  double speed = 1.0;       // playback speed, x real time
  render::OverlayOptions overlays;
  bool show_panel = true;
  std::string export_path = "blend.bvh";
  std::string message;      // last action's result, shown in the panel

  // Set by the panel, cleared by the App when it has acted on them.
  bool weights_changed = false;   // committed (slider released, reset, typed)
  bool mode_changed = false;
  bool export_requested = false;
};

}  // namespace gaitspace::viewer
