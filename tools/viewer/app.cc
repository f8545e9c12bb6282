#include "app.h"

#include <chrono>
#include <cstdio>

#include <GLFW/glfw3.h>

#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_sampling.h"
#include "gaitspace/physics/judged_motion.h"
#include "gaitspace/render/image_output.h"
#include "gaitspace/render/playback.h"
#include "panel.h"

namespace gaitspace::viewer {

namespace {

constexpr double kScreenshotDtS = 1.0 / 60.0;
constexpr double kVerdictWaitS = 300.0;   // a screenshot waits this long at most for the verdict

bool PhysicsMode(ViewMode m) { return m != ViewMode::kKinematic; }

}  // namespace

Expected<std::unique_ptr<App>> App::Create(const AppOptions& options) {
  Expected<controllers::Subject> input = controllers::Subject::Load(options.input, {});
  if (!input) return std::move(input).take_error();
  Expected<std::vector<double>> weights = input->ParseWeights(options.weights);
  if (!weights) return std::move(weights).take_error();
  std::unique_ptr<App> app(new App(options, std::move(input).value()));
  app->state_.gait_names = app->input_.GaitNames();
  app->state_.weights = *weights;
  app->state_.mode = options.mode;
  app->state_.playing = !options.paused;

  Expected<std::unique_ptr<Window>> window = Window::Open(options.width, options.height, "gaitspace view " + options.input);
  if (!window) return std::move(window).take_error();
  app->window_ = std::move(window).value();
  int w = 0, h = 0;
  app->window_->FramebufferSize(&w, &h);
  app->display_ = render::MakeDisplayModel(app->input_.model(), w, h);
  if (!app->display_) return Error{"view: cannot copy the MuJoCo model"};
  if (options.crowd > 0) {  // before the renderer: the crowd's extent sizes the display model
    if (Status st = app->MakeCrowd(); !st) return Error{st.error()};
  }
  app->scene_ = std::make_unique<render::WalkScene>(app->display_.get());
  app->renderer_ = std::make_unique<render::SceneRenderer>(app->display_.get(), false);
  app->camera_input_ = std::make_unique<CameraInput>(app->window_->handle(), &app->state_, app->scene_->camera());
  app->kin_.reset(mj_makeData(app->display_.get()));
  app->phys_.reset(mj_makeData(app->display_.get()));
  app->sim_ = std::make_unique<WalkSimulation>(app->input_, options.controller);
  app->verdict_ = std::make_unique<VerdictWorker>(app->input_);
  app->state_.weights_changed = true;  // first build
  if (Status st = app->ApplyChanges(); !st) return Error{st.error()};
  if (!options.export_bvh.empty()) {  // the export button's path, for scripts and the test
    app->state_.export_path = options.export_bvh;
    if (Status st = app->ExportBlend(); !st) return Error{"view: --export: " + st.error()};
    std::printf("wrote %s\n", options.export_bvh.c_str());
  }
  return app;
}

Status App::MakeCrowd() {
  int tried = 0;
  Expected<render::CrowdWalk> crowd = render::PlausibleCrowd(input_, options_.crowd, options_.crowd_blends, "view", &tried);
  if (!crowd) return Error{crowd.error()};
  Expected<std::unique_ptr<render::InstancedBones>> bones = render::InstancedBones::Create();
  if (!bones) return Error{"view: " + bones.error()};
  render::FitDisplayToCrowd(display_.get(), crowd->extent_m());
  crowd_.emplace(std::move(crowd).value());
  bones_ = std::move(bones).value();
  crowd_info_ = std::to_string(crowd_->num_characters()) + " walkers on " + std::to_string(crowd_->num_blends()) +
                " plausible blends (of " + std::to_string(tried) + " judged)";
  return Status::Ok();
}

App::~App() {
  // The workers use the input: stop them before it goes.
  verdict_.reset();
  sim_.reset();
}

Status App::ApplyChanges() {
  if (state_.weights_changed || state_.mode_changed) {
    const bool new_weights = state_.weights_changed || shown_weights_ != state_.weights;
    if (state_.mode_changed || !sim_started_) {
      if (crowd_) {
        scene_->SetCrowdView(crowd_->extent_m());
      } else {
        scene_->SetSideView(state_.mode == ViewMode::kBoth);
      }
    }
    state_.weights_changed = state_.mode_changed = false;
    sim_started_ = true;
    if (Status st = sim_->Restart(state_.weights, PhysicsMode(state_.mode)); !st) return st;
    shown_weights_ = state_.weights;
    if (new_weights) verdict_->Request(state_.weights);
  }
  if (state_.export_requested) {
    state_.export_requested = false;
    Status st = ExportBlend();
    state_.message = st ? "wrote " + state_.export_path : st.error();
  }
  return Status::Ok();
}

Status App::ExportBlend() const {
  if (!input_.set()) return Error{"export: a clip input has no blend"};
  // What `blend --bvh` writes: the motion the verdict judges, its feet cleaned.
  Expected<physics::JudgedMotion> m = input_.SampleJudged(shown_weights_, gait::GaitSamplingOptions{});
  if (!m) return Error{m.error()};
  return motion::WriteMotion(state_.export_path, m->motion);
}

void App::Draw(bool last_screenshot_frame, std::vector<unsigned char>* pixels) {
  std::vector<render::Figure> figures;
  const bool both = state_.mode == ViewMode::kBoth;
  if (state_.mode != ViewMode::kPhysics) {
    render::ShowReference(display_.get(), sim_->reference(), sim_->time_s(), both ? render::kBothOffsetM : 0.0, kin_.get());
    figures.push_back({kin_.get(), false, false});
  }
  if (PhysicsMode(state_.mode)) {
    if (std::optional<render::SimFrame> f = sim_->PhysicsFrame()) {
      render::ShowSimFrame(display_.get(), *f, both ? -render::kBothOffsetM : 0.0, phys_.get());
      figures.push_back({phys_.get(), true, true});
    }
  }
  int w = 0, h = 0;
  window_->FramebufferSize(&w, &h);
  const mjrRect viewport{0, 0, w, h};
  if (!figures.empty()) {
    Eigen::Vector3d look_at = render::FollowPoint(input_.humanoid(), figures);
    if (crowd_) look_at = 0.5 * (look_at + crowd_->Centre(crowd_time_s_));
    scene_->Update(display_.get(), input_.humanoid(), figures, state_.overlays, look_at);
  }
  renderer_->Render(viewport, *scene_);
  if (crowd_) {
    if (Status st = crowd_->Bones(crowd_time_s_, &bone_list_); !st) {
      state_.message = st.error();
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      mjvScene* s = scene_->scene();
      bones_->Draw(mjv_averageCamera(s->camera, s->camera + 1), viewport, bone_list_);
      draw_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
  }

  window_->BeginFrame();
  PanelInfo info;
  info.time_s = sim_->time_s();
  info.fps = fps_;
  info.physics_status = sim_->PhysicsStatus();
  info.note = sim_->note();
  if (crowd_) {
    char line[160];
    std::snprintf(line, sizeof line, "%s\npose %.2f ms, bones %.2f ms, draw %.2f ms (submit)", crowd_info_.c_str(),
                  crowd_->evaluate_ms(), crowd_->bones_ms(), draw_ms_);
    info.crowd = line;
  }
  if (last_screenshot_frame) verdict_->WaitIdle(kVerdictWaitS);
  info.verdict = verdict_->Latest(&info.verdict_busy);
  info.verdict_current = info.verdict && info.verdict->weights == state_.weights;
  DrawPanel(state_, info);
  window_->EndFrame(pixels);
}

int App::Run() {
  using Clock = std::chrono::steady_clock;
  const bool screenshot = !options_.screenshot.empty();
  Clock::time_point last = Clock::now();
  std::vector<unsigned char> pixels;
  for (int frame = 0; !window_->ShouldClose(); ++frame) {
    const Clock::time_point now = Clock::now();
    const double wall_dt = std::chrono::duration<double>(now - last).count();
    last = now;
    fps_ = wall_dt > 0 ? 0.9 * fps_ + 0.1 / wall_dt : fps_;
    if (Status st = ApplyChanges(); !st) state_.message = st.error();
    const double dt = screenshot ? kScreenshotDtS : std::min(wall_dt, 0.1);
    if (state_.playing) {
      sim_->Advance(dt, state_.speed);
      crowd_time_s_ += dt * state_.speed;
    } else if (state_.step_once) {
      sim_->Step();
      crowd_time_s_ += WalkSimulation::kStepS;
    }
    state_.step_once = false;
    const bool last_frame = screenshot && frame + 1 >= options_.frames;
    Draw(last_frame, last_frame ? &pixels : nullptr);
    if (last_frame) {
      int w = 0, h = 0;
      window_->FramebufferSize(&w, &h);
      if (Status st = render::WritePng(options_.screenshot, pixels, w, h); !st) {
        std::fprintf(stderr, "gaitspace: %s\n", st.error().c_str());
        return 2;
      }
      return 0;
    }
  }
  return 0;
}

}  // namespace gaitspace::viewer
