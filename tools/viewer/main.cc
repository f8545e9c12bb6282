// gaitspace-viewer (also `gaitspace view`): the interactive viewer of a gait set's blends or a
// clip on the physics check's humanoid. Parsing only; the App does the rest.
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <mujoco/mujoco.h>

#include "app.h"
#include "controllers/controller_registry.h"

namespace {

constexpr int kExitBadInput = 2;

// One insertion per warning, so that warnings of parallel workers do not interleave mid-line.
void MuJoCoWarning(const char* message) { std::cerr << ("gaitspace: MuJoCo warning: " + std::string(message) + "\n"); }

}  // namespace

int main(int argc, char** argv) {
  mju_user_warning = MuJoCoWarning;
  gaitspace::viewer::AppOptions o;
  std::string mode = "kinematic";
  std::string size = "1280x800";
  CLI::App cli{"gaitspace view: blend gaits with sliders and watch the humanoid walk them (kinematic and physics)"};
  cli.add_option("input", o.input, "SET.json or CLIP.bvh")->required();
  cli.add_option("--weights", o.weights, "Initial weights NAME=W,... (missing gaits weigh 0)");
  cli.add_option("--mode", mode, "kinematic, physics or both")->capture_default_str()->check(
      CLI::IsMember({"kinematic", "physics", "both"}));
  cli.add_option("--size", size, "Window size WxH")->capture_default_str();
  cli.add_option("--screenshot", o.screenshot, "Draw --frames frames, write the window (scene and panel) as PNG, exit");
  cli.add_option("--frames", o.frames, "Frames before the screenshot (1/60 s of walk each)")->check(CLI::Range(1, 100000));
  cli.add_flag("--paused", o.paused, "Start paused");
  cli.add_option("--export", o.export_bvh, "Write the initial blend as BVH (as the panel's export button: 4 strides, 30 fps)");
  cli.add_option("--controller", o.controller, "The physics mode's tracking controller (the verdict panel judges with whole_body, as `check`)")
      ->capture_default_str()
      ->check(CLI::IsMember(gaitspace::controllers::ControllerNames()));
  cli.add_option("--crowd", o.crowd, "Sets: this many walkers on random plausible blends beside the humanoid, drawn instanced")
      ->check(CLI::Range(0, gaitspace::render::CrowdWalkOptions::kMaxCharacters));
  cli.add_option("--crowd-blends", o.crowd_blends.count, "The crowd's plausible blends (each judged by the check at start)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cli.add_option("--crowd-tries", o.crowd_blends.tries, "Candidate blends judged at most (the average first, then random)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return cli.exit(e);
    std::cerr << "gaitspace: view: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  }
  if (std::sscanf(size.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 64 || o.height < 64) {
    std::cerr << "gaitspace: view: --size must be WxH, e.g. 1280x800\n";
    return kExitBadInput;
  }
  if (!o.screenshot.empty() && o.frames == 0) o.frames = 60;
  o.mode = mode == "physics" ? gaitspace::viewer::ViewMode::kPhysics
           : mode == "both"  ? gaitspace::viewer::ViewMode::kBoth
                             : gaitspace::viewer::ViewMode::kKinematic;
  gaitspace::Expected<std::unique_ptr<gaitspace::viewer::App>> app = gaitspace::viewer::App::Create(o);
  if (!app) {
    std::cerr << "gaitspace: " << app.error() << "\n";
    return kExitBadInput;
  }
  return (*app)->Run();
}
