#include "gaitspace/render/render_job.h"

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "gaitspace/render/image_output.h"
#include "gaitspace/render/offscreen_context.h"
#include "gaitspace/render/playback.h"
#include "gaitspace/render/scene_renderer.h"
#include "controllers/subject.h"

namespace gaitspace::render {

namespace {


using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string FramePath(const std::string& pattern, int i) {
  std::vector<char> buf(pattern.size() + 32);
  std::snprintf(buf.data(), buf.size(), pattern.c_str(), i);  // NOLINT: pattern checked by ClassifyOutput
  return buf.data();
}

const char* ModeName(RenderMode mode) {
  switch (mode) {
    case RenderMode::kKinematic: return "kinematic";
    case RenderMode::kPhysics: return "physics";
    case RenderMode::kBoth: return "kinematic | physics (blue)";
  }
  return "";
}

// Draws frames and hands them to an output.
class FrameDrawer {
 public:
  FrameDrawer(const controllers::Subject& input, const mjModel* display, const physics::Reference& reference,
              const std::vector<SimFrame>& sim, const RenderOptions& o)
      : input_(input), m_(display), reference_(reference), sim_(sim), o_(o), scene_(display),
        renderer_(display, true), kin_(mj_makeData(display)), phys_(mj_makeData(display)) {
    scene_.SetSideView(o.mode == RenderMode::kBoth);
  }

  bool ok() const { return renderer_.offscreen_width() >= o_.width && renderer_.offscreen_height() >= o_.height; }

  // Walks `crowd` beside the humanoid from now on (needs the GL context current).
  Status AddCrowd(CrowdWalk crowd) {
    Expected<std::unique_ptr<InstancedBones>> bones = InstancedBones::Create();
    if (!bones) return Error{bones.error()};
    bones_ = std::move(bones).value();
    crowd_.emplace(std::move(crowd));
    scene_.SetCrowdView(crowd_->extent_m());
    return Status::Ok();
  }
  double crowd_ms() const { return crowd_frames_ > 0 ? crowd_ms_ / crowd_frames_ : 0.0; }

  Expected<const std::vector<unsigned char>*> Draw(double t) {
    std::vector<Figure> figures;
    const bool both = o_.mode == RenderMode::kBoth;
    if (o_.mode != RenderMode::kPhysics) {
      ShowReference(m_, reference_, t, both ? kBothOffsetM : 0.0, kin_.get());
      figures.push_back({kin_.get(), false, false});
    }
    if (o_.mode != RenderMode::kKinematic) {
      if (const SimFrame* f = FrameAt(sim_, t)) {
        ShowSimFrame(m_, *f, both ? -kBothOffsetM : 0.0, phys_.get());
        figures.push_back({phys_.get(), true, true});
      }
    }
    const mjrRect viewport{0, 0, o_.width, o_.height};
    Eigen::Vector3d look_at = FollowPoint(input_.humanoid(), figures);
    if (crowd_) look_at = 0.5 * (look_at + crowd_->Centre(t));
    scene_.Update(m_, input_.humanoid(), figures, o_.overlays, look_at);
    renderer_.Render(viewport, scene_);
    if (crowd_) {
      if (Status st = crowd_->Bones(t, &bone_list_); !st) return Error{st.error()};
      crowd_ms_ += crowd_->evaluate_ms() + crowd_->bones_ms();
      ++crowd_frames_;
      mjvScene* s = scene_.scene();
      bones_->Draw(mjv_averageCamera(s->camera, s->camera + 1), viewport, bone_list_);
    }
    if (o_.text) {
      char time[64];
      std::snprintf(time, sizeof time, "%.2f s", t);
      std::string mode = ModeName(o_.mode);
      if (o_.mode != RenderMode::kKinematic && o_.controller != "whole_body") mode += ", " + o_.controller;
      if (o_.mode != RenderMode::kKinematic && !o_.assist) mode += ", assist off";
      std::string labels = "mode\nweights\ntime";
      std::string values = mode + "\n" + (o_.weights.empty() ? "average" : o_.weights) + "\n" + time;
      if (crowd_) {
        char line[96];
        std::snprintf(line, sizeof line, "\n%d walkers, %d plausible blends", crowd_->num_characters(),
                      crowd_->num_blends());
        labels.append("\ncrowd");
        values.append(line);
      }
      renderer_.Text(viewport, labels, values);
    }
    renderer_.ReadPixels(viewport, &rgb_);
    return &rgb_;
  }

 private:
  const controllers::Subject& input_;
  const mjModel* m_;
  const physics::Reference& reference_;
  const std::vector<SimFrame>& sim_;
  const RenderOptions& o_;
  WalkScene scene_;
  SceneRenderer renderer_;
  physics::MjDataPtr kin_, phys_;
  std::vector<unsigned char> rgb_;
  std::optional<CrowdWalk> crowd_;
  std::unique_ptr<InstancedBones> bones_;
  std::vector<BoneInstance> bone_list_;
  double crowd_ms_ = 0;
  int crowd_frames_ = 0;
};

}  // namespace

std::optional<RenderMode> ParseRenderMode(const std::string& name) {
  if (name == "kinematic") return RenderMode::kKinematic;
  if (name == "physics") return RenderMode::kPhysics;
  if (name == "both") return RenderMode::kBoth;
  return std::nullopt;
}

namespace {

// A file name with exactly one printf counter, "%d", "%4d" or "%04d" (by hand, not std::regex:
// GCC 12's regex headers trip -Wmaybe-uninitialized in the sanitizer build).
bool HasOneCounter(const std::string& name) {
  const size_t p = name.find('%');
  if (p == std::string::npos || name.find('%', p + 1) != std::string::npos) return false;
  size_t i = p + 1;
  if (i < name.size() && name[i] == '0') ++i;
  if (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i]))) ++i;
  return i < name.size() && name[i] == 'd';
}

}  // namespace

std::optional<OutputKind> ClassifyOutput(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".png") {
    const std::string name = std::filesystem::path(path).filename().string();
    const size_t percent = path.find('%');
    if (percent == std::string::npos) return OutputKind::kPng;
    // One counter, in the file name (snprintf formats the whole path).
    if (percent >= path.size() - name.size() && HasOneCounter(name)) return OutputKind::kPngSequence;
    return std::nullopt;
  }
  if (ext == ".mp4" || ext == ".mkv" || ext == ".webm" || ext == ".gif") return OutputKind::kVideo;
  return std::nullopt;
}

bool RenderOptions::IsValid(std::string* error) const {
  if (input.empty()) {
    *error = "render: give SET.json or CLIP.bvh";
  } else if (output.empty()) {
    *error = "render: give -o OUT.png or OUT.mp4";
  } else if (!ClassifyOutput(output)) {
    *error = output + ": unknown output kind (use .png, NAME_%04d.png for a sequence, or .mp4)";
  } else if (!(seconds > 0 && seconds <= 600)) {
    *error = "render: --seconds must be in (0, 600]";
  } else if (!(at_s >= 0 && at_s <= 600)) {
    *error = "render: --at must be in [0, 600]";
  } else if (width < 16 || width > 4096 || height < 16 || height > 4096) {
    *error = "render: --size must be WxH with each side in [16, 4096]";
  } else if (!(fps > 0 && fps <= 240)) {
    *error = "render: --fps must be in (0, 240]";
  } else if (crowd < 0 || crowd > CrowdWalkOptions::kMaxCharacters) {
    *error = "render: --crowd must be in [0, " + std::to_string(CrowdWalkOptions::kMaxCharacters) + "]";
  } else if (crowd > 0 && !crowd_blends.IsValid(error)) {
    *error = "render: " + *error;
  } else {
    return true;
  }
  return false;
}

Expected<RenderSummary> RunRender(const RenderOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) return Error{why};
  const OutputKind kind = *ClassifyOutput(o.output);
  const Clock::time_point t0 = Clock::now();
  if (kind == OutputKind::kVideo && !FindFfmpeg()) {
    return Error{o.output + ": video output needs the ffmpeg program, which is not on PATH (install ffmpeg, or "
                            "write a .png)"};
  }
  Expected<controllers::Subject> input = controllers::Subject::Load(o.input, {});
  if (!input) return std::move(input).take_error();
  Expected<std::vector<double>> weights = input->ParseWeights(o.weights);
  if (!weights) return std::move(weights).take_error();
  const double span_s = kind == OutputKind::kPng ? o.at_s : o.seconds;
  Expected<controllers::ShownReference> ref = input->Reference(*weights, span_s + 0.1);
  if (!ref) return std::move(ref).take_error();

  RenderSummary summary;
  summary.note = ref->note;
  std::vector<SimFrame> sim;
  if (o.mode != RenderMode::kKinematic) {
    TrackOptions to;
    to.record_every_s = 1.0 / o.fps;
    to.max_seconds = span_s + 0.1;
    to.assist = o.assist;
    to.controller = o.controller;
    Expected<TrackSummary> track = TrackReference(input->humanoid(), input->model(), ref->reference, to,
                                                  [&sim](SimFrame&& f) { sim.push_back(std::move(f)); });
    if (!track) return Error{o.input + ": physics: " + track.error()};
    summary.track = std::move(track).value();
  }

  Expected<std::unique_ptr<OffscreenContext>> gl = OffscreenContext::Create();
  if (!gl) return std::move(gl).take_error();
  summary.gl_renderer = (*gl)->renderer();
  physics::MjModelPtr display = MakeDisplayModel(input->model(), o.width, o.height);
  if (!display) return Error{"render: cannot copy the MuJoCo model"};
  // The crowd before the drawer: its extent sizes the display model's floor and far plane,
  // which MuJoCo's renderer takes when it is made.
  std::optional<CrowdWalk> crowd;
  if (o.crowd > 0) {
    Expected<CrowdWalk> walk = PlausibleCrowd(*input, o.crowd, o.crowd_blends, "render", &summary.crowd_tried);
    if (!walk) return std::move(walk).take_error();
    crowd.emplace(std::move(walk).value());
    FitDisplayToCrowd(display.get(), crowd->extent_m());
    summary.crowd_blends = crowd->num_blends();
  }
  FrameDrawer drawer(*input, display.get(), ref->reference, sim, o);
  if (!drawer.ok()) return Error{"render: MuJoCo could not make a " + std::to_string(o.width) + "x" +
                                 std::to_string(o.height) + " offscreen framebuffer"};
  if (crowd) {
    if (Status st = drawer.AddCrowd(std::move(*crowd)); !st) return Error{"render: " + st.error()};
  }
  summary.prepare_wall_s = Since(t0);

  const Clock::time_point t1 = Clock::now();
  const int n = kind == OutputKind::kPng ? 1 : std::max(1, static_cast<int>(std::floor(o.seconds * o.fps + 1e-9)));
  std::optional<VideoWriter> video;
  if (kind == OutputKind::kVideo) {
    Expected<VideoWriter> v = VideoWriter::Open(o.output, o.width, o.height, o.fps);
    if (!v) return std::move(v).take_error();
    video.emplace(std::move(v).value());
  }
  for (int i = 0; i < n; ++i) {
    const double t = kind == OutputKind::kPng ? o.at_s : i / o.fps;
    Expected<const std::vector<unsigned char>*> drawn = drawer.Draw(t);
    if (!drawn) return Error{o.input + ": " + drawn.error()};
    const std::vector<unsigned char>& rgb = **drawn;
    Status st = kind == OutputKind::kVideo ? video->AddFrame(rgb)
                : kind == OutputKind::kPng ? WritePng(o.output, rgb, o.width, o.height)
                                           : WritePng(FramePath(o.output, i), rgb, o.width, o.height);
    if (!st) return Error{st.error()};
    ++summary.frames;
  }
  if (video) {
    if (Status st = video->Close(); !st) return Error{st.error()};
  }
  summary.render_wall_s = Since(t1);
  summary.crowd_ms = drawer.crowd_ms();
  return summary;
}

}  // namespace gaitspace::render
