// App: the viewer. Owns everything it runs on (no globals): the walk input, the user's
// ViewerState, the window, MuJoCo's scene and renderer, the simulation clock and the verdict
// worker. Per frame: input (GLFW callbacks, panel) edits the state, the App applies what
// changed (rebuild the reference and restart physics on new weights or mode, export), advances
// the simulation by the frame's wall time, then draws scene, overlays and panel.
//
// With --crowd N (sets), N walkers on random plausible blends (render/plausible_blends.h, judged
// once at start) walk beside the humanoid (render/crowd_walk.h), drawn instanced over MuJoCo's
// scene (render/instanced_bones.h); the camera pulls back to show them.
//
// --screenshot runs are reproducible: each frame advances the clock by exactly 1/60 s instead
// of the wall time, the last frame waits for the verdict of the weights, and its framebuffer
// (scene and panel) is written as PNG before the App exits.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "camera_input.h"
#include "gaitspace/base/expected.h"
#include "gaitspace/render/crowd_walk.h"
#include "gaitspace/render/instanced_bones.h"
#include "gaitspace/render/plausible_blends.h"
#include "gaitspace/render/scene_renderer.h"
#include "controllers/subject.h"
#include "gaitspace/render/walk_scene.h"
#include "simulation.h"
#include "verdict_worker.h"
#include "viewer_state.h"
#include "window.h"

namespace gaitspace::viewer {

struct AppOptions {
  std::string input;    // SET.json or CLIP.bvh
  std::string weights;  // NAME=W,... initial weights
  ViewMode mode = ViewMode::kKinematic;
  int width = 1280, height = 800;
  std::string screenshot;  // write the last frame here and exit
  int frames = 0;          // with screenshot: frames to draw first, >= 1
  bool paused = false;
  std::string export_bvh;  // write the initial blend here as the panel's "export BVH" does
  std::string controller = "whole_body";  // the physics mode's tracker (controllers/controller_registry.h)
  int crowd = 0;  // walkers on random plausible blends beside the humanoid (sets), 0: none
  render::PlausibleBlendOptions crowd_blends;
};

class App {
 public:
  // Loads the input and opens the window. Errors: bad input (one line naming the file), weight
  // names not in the set, no display.
  static Expected<std::unique_ptr<App>> Create(const AppOptions& options);
  ~App();
  // Runs until the window closes (or the screenshot is written); the process exit code.
  int Run();

 private:
  App(const AppOptions& options, controllers::Subject input) : options_(options), input_(std::move(input)) {}
  Status ApplyChanges();  // acts on ViewerState's change flags
  void Draw(bool last_screenshot_frame, std::vector<unsigned char>* pixels);
  Status ExportBlend() const;
  Status MakeCrowd();  // options_.crowd walkers (after the window: needs its GL context)

  AppOptions options_;
  controllers::Subject input_;
  ViewerState state_;
  std::unique_ptr<Window> window_;
  physics::MjModelPtr display_;
  std::unique_ptr<render::WalkScene> scene_;
  std::unique_ptr<render::SceneRenderer> renderer_;
  std::unique_ptr<CameraInput> camera_input_;
  std::unique_ptr<WalkSimulation> sim_;
  std::unique_ptr<VerdictWorker> verdict_;
  physics::MjDataPtr kin_, phys_;
  std::vector<double> shown_weights_;  // the weights the simulation runs
  double fps_ = 0;
  bool sim_started_ = false;
  std::optional<render::CrowdWalk> crowd_;
  std::unique_ptr<render::InstancedBones> bones_;
  std::vector<render::BoneInstance> bone_list_;
  double crowd_time_s_ = 0;  // the crowd's own clock: new weights restart the humanoid, not it
  double draw_ms_ = 0;       // the crowd's instanced draw, last frame
  std::string crowd_info_;   // how its blends were found
};

}  // namespace gaitspace::viewer
