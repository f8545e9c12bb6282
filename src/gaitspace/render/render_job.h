// The headless render job behind `gaitspace render`: a blend of a gait set (or a clip) on the
// physics check's humanoid, drawn by MuJoCo's renderer into an offscreen EGL context (no
// display) and written as one PNG, a numbered PNG sequence or a video through ffmpeg.
//
// Modes: kinematic (the reference the check judges, feet cleaned), physics (the whole-body
// tracker with its root assist following that reference live: tracked_motion.h), both (the two
// side by side, 1 m apart; the physics figure is tinted blue). Frames are taken at t = i / fps
// for i < seconds x fps; a single PNG is the frame at `at_s`. The camera follows the walker.
// With a crowd (sets): `crowd` walkers on random plausible blends (plausible_blends.h) walk
// beside the humanoid (crowd_walk.h), drawn as instanced bones (instanced_bones.h), and the
// camera pulls back to show them.
#pragma once

#include <optional>
#include <string>

#include "gaitspace/base/expected.h"
#include "gaitspace/render/crowd_walk.h"
#include "gaitspace/render/plausible_blends.h"
#include "gaitspace/render/tracked_motion.h"
#include "gaitspace/render/walk_scene.h"

namespace gaitspace::render {

enum class RenderMode { kKinematic, kPhysics, kBoth };
std::optional<RenderMode> ParseRenderMode(const std::string& name);  // "kinematic", "physics", "both"

enum class OutputKind { kPng, kPngSequence, kVideo };
// .png (a '%d' / '%0Nd' in the name makes a numbered sequence), .mp4 / .mkv / .webm / .gif
// (video); nullopt for anything else.
std::optional<OutputKind> ClassifyOutput(const std::string& path);

struct RenderOptions {
  std::string input;    // SET.json or CLIP.bvh
  std::string weights;  // NAME=W,... (sets only; empty: the average)
  std::string output;
  RenderMode mode = RenderMode::kKinematic;
  double seconds = 4.0;  // length of a video or sequence, in (0, 600]
  double at_s = 1.0;     // time of a single PNG, in [0, 600]
  int width = 640, height = 480;  // each in [16, 4096]
  double fps = 30.0;     // in (0, 240]
  OverlayOptions overlays;
  bool text = true;      // mode, weights and time in the top-left corner
  bool assist = true;    // physics and both: the tracker's root residual (off: the walk on its own, until it falls)
  std::string controller = "whole_body";  // physics and both: the tracker (controllers/controller_registry.h)
  int crowd = 0;                 // walkers beside the humanoid, 0: none; in [0, CrowdWalkOptions::kMaxCharacters]
  PlausibleBlendOptions crowd_blends;  // how the crowd's blends are found
  bool IsValid(std::string* error) const;
};

struct RenderSummary {
  int frames = 0;
  double render_wall_s = 0;  // drawing, reading back and encoding the frames
  double prepare_wall_s = 0;  // loading, reference, simulation
  std::string gl_renderer;
  std::string note;                  // e.g. why the feet were not cleaned
  std::optional<TrackSummary> track;  // physics and both modes
  int crowd_blends = 0, crowd_tried = 0;  // with a crowd: the plausible blends it walks, of the candidates judged
  double crowd_ms = 0;               // with a crowd: mean time per frame to pose it (evaluator, joints, bones)
  double frames_per_s() const { return render_wall_s > 0 ? frames / render_wall_s : 0; }
};

// Errors (one line naming the file or option): invalid options, unreadable input, unknown
// weight names, no ffmpeg for a video, no offscreen OpenGL.
Expected<RenderSummary> RunRender(const RenderOptions& options);

}  // namespace gaitspace::render
