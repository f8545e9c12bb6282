// gaitspace demo: the main job on the shipped default (the procedural walker). At this stage
// it synthesises every preset style, writes it as BVH, reads it back and checks what the
// library recovers (units, up axis, height, stride period) against the known ground truth.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli_util.h"
#include "commands.h"
#include "gaitspace/gait/stride_period.h"
#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/motion/procedural_walker.h"

namespace gaitspace::cli {

namespace {

struct DemoArgs {
  std::string out_dir = "out/demo";
};

int RunDemo(const DemoArgs& args) {
  std::error_code ec;
  std::filesystem::create_directories(args.out_dir, ec);
  if (ec) return Fail(args.out_dir + ": cannot create directory: " + ec.message());
  std::printf("gaitspace demo: procedural walks -> BVH -> read back (files in %s)\n\n", args.out_dir.c_str());
  std::printf("%-10s %8s %8s %8s %10s %10s %7s\n", "style", "speed", "period", "est.", "period err", "height", "units");
  int failures = 0;
  for (const std::string& name : motion::WalkStyleNames()) {
    motion::WalkOptions options;
    options.style = *motion::WalkStyleByName(name);
    Expected<motion::Motion> walk = motion::SynthesizeWalk(options);
    if (!walk) return Fail(name + ": " + walk.error());
    const std::string path = args.out_dir + "/walk_" + name + ".bvh";
    if (Status st = motion::WriteMotion(path, *walk); !st) return Fail(st.error());
    Expected<motion::Motion> back = motion::ReadMotion(path);
    if (!back) return Fail(back.error());
    const double truth = motion::StridePeriod(options.style);
    const Expected<gait::StridePeriod> est = gait::EstimateStridePeriod(*back);
    const motion::BodyMeasures body = motion::MeasureBody({back->skeleton, back->clip}, back->X_WS());
    const double err = est ? std::abs(est->period_s - truth) / truth : NAN;
    if (!est || err > 0.01) ++failures;
    std::printf("%-10s %6.2f/s %7.3fs %7.3fs %9.2f%% %9.2fm %4s/%s\n", name.c_str(), options.style.speed_mps, truth,
                est ? est->period_s : NAN, 100.0 * err, body.standing_height,
                std::string(motion::LengthUnitName(back->source.unit)).c_str(),
                std::string(motion::UpAxisName(back->source.up)).c_str());
  }
  std::printf("\n%s\n", failures == 0 ? "all stride periods recovered within 1%" : "some stride periods were missed");
  return failures == 0 ? kExitOk : 1;
}

}  // namespace

void RegisterDemo(CLI::App& app, Runner* run) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* sub = app.add_subcommand("demo", "Run the main job on the shipped default walks");
  sub->add_option("-o,--out-dir", args->out_dir, "Folder for the demo's output")->capture_default_str();
  sub->callback([args, run] { *run = [args] { return RunDemo(*args); }; });
}

}  // namespace gaitspace::cli
