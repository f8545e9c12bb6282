// gaitspace render (SET.json --weights NAME=W,... | CLIP.bvh) -o walk.mp4|frame.png: draw the
// walk headless (no display: EGL surfaceless) with MuJoCo's renderer; --crowd N adds N walkers on
// random plausible blends, drawn instanced.
#include <csignal>
#include <cstdio>
#include <memory>

#include "cli_util.h"
#include "commands.h"
#include "controllers/controller_registry.h"
#include "gaitspace/render/render_job.h"

namespace gaitspace::cli {

namespace {

struct RenderArgs {
  render::RenderOptions options;
  std::string mode = "kinematic";
  std::string assist = "on";
  std::string size = "640x480";
  bool no_overlays = false;
  bool quiet = false;
};

int RunRenderCommand(RenderArgs& a) {
  render::RenderOptions& o = a.options;
  const std::optional<render::RenderMode> mode = render::ParseRenderMode(a.mode);
  if (!mode) return Fail("render: --mode must be kinematic, physics or both");
  o.mode = *mode;
  o.assist = a.assist == "on";
  if (std::sscanf(a.size.c_str(), "%dx%d", &o.width, &o.height) != 2) return Fail("render: --size must be WxH, e.g. 640x480");
  if (a.no_overlays) o.overlays = render::OverlayOptions{false, false, false, false};
  std::signal(SIGPIPE, SIG_IGN);  // a dying ffmpeg is reported by VideoWriter, not by a signal
  Expected<render::RenderSummary> r = render::RunRender(o);
  if (!r) return Fail(r.error());
  if (!r->note.empty()) std::fprintf(stderr, "gaitspace: render: %s\n", r->note.c_str());
  if (!a.quiet) {
    std::printf("%s: %d frame(s) %dx%d in %.2f s (%.1f frames/s; preparation %.2f s) on %s\n", o.output.c_str(),
                r->frames, o.width, o.height, r->render_wall_s, r->frames_per_s(), r->prepare_wall_s,
                r->gl_renderer.c_str());
    if (r->track) std::printf("physics: %s\n", r->track->BriefReport().c_str());
    if (o.crowd > 0) {
      std::printf("crowd: %d walkers on %d plausible blends (of %d judged), %.2f ms a frame to pose\n", o.crowd,
                  r->crowd_blends, r->crowd_tried, r->crowd_ms);
    }
  }
  return kExitOk;
}

}  // namespace

void RegisterRender(CLI::App& app, Runner* run) {
  auto a = std::make_shared<RenderArgs>();
  render::RenderOptions& o = a->options;
  CLI::App* sub = app.add_subcommand("render", "Render a blend or a clip headless to PNG or video (MuJoCo, EGL)");
  sub->add_option("input", o.input, "SET.json (with --weights) or CLIP.bvh")->required();
  sub->add_option("--weights", o.weights, "NAME=W,... for a gait set (missing gaits weigh 0; none: the average)");
  sub->add_option("-o,--output", o.output, "OUT.png (one frame), OUT_%04d.png (a sequence) or OUT.mp4 (needs ffmpeg)")
      ->required();
  sub->add_option("--mode", a->mode, "kinematic (the judged reference), physics (the tracker following it), both")
      ->capture_default_str();
  sub->add_option("--assist", a->assist,
                  "physics, both: the tracker's root assist (on), or none (off: the walk on its own, until it falls)")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  sub->add_option("--controller", o.controller,
                  "physics, both: the tracking controller (whole_body: the default tracker, as `check` judges)")
      ->capture_default_str()
      ->check(CLI::IsMember(controllers::ControllerNames()));
  sub->add_option("--seconds", o.seconds, "Length of a video or sequence")->capture_default_str();
  sub->add_option("--at", o.at_s, "Time of a single PNG frame, s")->capture_default_str();
  sub->add_option("--size", a->size, "Image size WxH")->capture_default_str();
  sub->add_option("--fps", o.fps, "Frames per second")->capture_default_str();
  sub->add_option("--crowd", o.crowd, "Sets: this many walkers on random plausible blends beside the humanoid (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, render::CrowdWalkOptions::kMaxCharacters));
  sub->add_option("--crowd-blends", o.crowd_blends.count, "The crowd's plausible blends (each judged by the check)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  sub->add_option("--crowd-tries", o.crowd_blends.tries, "Candidate blends judged at most (the average first, then random)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  sub->add_option("--crowd-seed", o.crowd_blends.seed, "Seed of the candidate blends")->capture_default_str();
  sub->add_flag("--no-overlays", a->no_overlays, "Hide the CoM, support polygon, ZMP and contact forces");
  sub->add_flag("--no-text", [o = &o](std::int64_t) { o->text = false; }, "Hide the mode / weights / time text");
  sub->add_flag("--quiet", a->quiet, "Print nothing on success");
  sub->callback([a, run] { *run = [a] { return RunRenderCommand(*a); }; });
}

}  // namespace gaitspace::cli
