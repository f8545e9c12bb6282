// gaitspace synth [--style NAME] [style overrides] -o OUT.bvh: the procedural walker.
#include <cmath>
#include <iostream>
#include <memory>

#include "cli_util.h"
#include "commands.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/motion/procedural_walker.h"

namespace gaitspace::cli {

namespace {

constexpr double kUnset = NAN;

struct SynthArgs {
  std::string style = "normal";
  std::string out;
  bool list = false;
  int cycles = 4;
  double fps = 60.0;
  double stature = kUnset;
  // Style overrides; NaN = keep the preset's value.
  double speed = kUnset, cadence = kUnset, step_width = kUnset, trunk_lean = kUnset, knee_lift = kUnset,
         arm_swing = kUnset, bounce = kUnset, duty = kUnset;
};

void Override(double flag, double* field) {
  if (!std::isnan(flag)) *field = flag;
}

int RunSynth(const SynthArgs& args) {
  if (args.list) {
    for (const std::string& name : motion::WalkStyleNames()) std::cout << name << "\n";
    for (const std::string& name : motion::RunStyleNames()) std::cout << name << " (a run: flight in every step)\n";
    return kExitOk;
  }
  if (args.out.empty()) return Fail("synth: -o OUT.bvh is required");
  Expected<motion::WalkStyle> style = motion::WalkStyleByName(args.style);
  if (!style) return Fail(style.error());
  motion::WalkOptions options;
  options.style = *style;
  Override(args.speed, &options.style.speed_mps);
  Override(args.cadence, &options.style.cadence_steps_per_min);
  Override(args.step_width, &options.style.step_width_m);
  Override(args.trunk_lean, &options.style.trunk_lean_deg);
  Override(args.knee_lift, &options.style.knee_lift_m);
  Override(args.arm_swing, &options.style.arm_swing_deg);
  Override(args.bounce, &options.style.bounce_m);
  Override(args.duty, &options.style.duty_factor);
  Override(args.stature, &options.body.stature_m);
  options.cycles = args.cycles;
  options.fps = args.fps;
  Expected<motion::Motion> walk = motion::SynthesizeWalk(options);
  if (!walk) return Fail(walk.error());
  if (Status st = motion::WriteMotion(args.out, *walk); !st) return Fail(st.error());
  return kExitOk;
}

}  // namespace

void RegisterSynth(CLI::App& app, Runner* run) {
  auto a = std::make_shared<SynthArgs>();
  CLI::App* sub = app.add_subcommand("synth", "Generate a looping procedural walk (zero foot skate by construction)");
  sub->add_option("-o,--output", a->out, "Output BVH file");
  sub->add_option("--style", a->style, "Preset style (see --list-styles)")->capture_default_str();
  sub->add_flag("--list-styles", a->list, "Print the preset style names and exit");
  sub->add_option("--cycles", a->cycles, "Number of strides")->capture_default_str()->check(CLI::Range(1, 1000));
  sub->add_option("--fps", a->fps, "Frames per second")->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  sub->add_option("--stature", a->stature, "Body height in metres (default 1.75)");
  sub->add_option("--speed", a->speed, "Walking speed, m/s");
  sub->add_option("--cadence", a->cadence, "Steps per minute");
  sub->add_option("--step-width", a->step_width, "Lateral distance between the feet, m");
  sub->add_option("--trunk-lean", a->trunk_lean, "Forward trunk lean, degrees");
  sub->add_option("--knee-lift", a->knee_lift, "Swing foot clearance, m");
  sub->add_option("--arm-swing", a->arm_swing, "Arm swing amplitude, degrees");
  sub->add_option("--bounce", a->bounce, "Vertical pelvis bounce amplitude, m (walks only)");
  sub->add_option("--duty", a->duty, "Stance fraction of a stride: > 0.5 walks, < 0.5 runs (flight)");
  sub->callback([a, run] { *run = [a] { return RunSynth(*a); }; });
}

}  // namespace gaitspace::cli
