// gaitspace blend SET.json --weights NAME=W,...: blend or extrapolate gaits; write the blend as
// a gait set, as BVH and/or as glTF 2.0 (.glb, one animation named by the weights).
#include <cstdio>
#include <memory>

#include "cli_util.h"
#include "commands.h"
#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_sampling.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/motion/gltf_writer.h"
#include "controllers/subject.h"
#include "gaitspace/physics/judged_motion.h"

namespace gaitspace::cli {

namespace {

struct BlendArgs {
  std::string set;
  std::string weights;
  std::string out_json;
  std::string out_bvh;
  std::string out_gltf;
  std::string name = "blend";
  int cycles = 4;
  double fps = 30.0;
  std::string feet = "clean";
};

int RunBlend(const BlendArgs& args) {
  Expected<gait::GaitSet> set = gait::ReadGaitSet(args.set);
  if (!set) return Fail(set.error());
  Expected<std::vector<gait::GaitWeight>> weights = gait::ParseWeights(args.weights);
  if (!weights) return Fail(weights.error());
  Expected<gait::PostureSeries> blend = gait::BlendGaits(*set, *weights);
  if (!blend) return Fail(args.set + ": " + blend.error());
  std::printf("blend: period %.3f s, speed %.3f m/s, stride length %.3f m\n", blend->period_s(), blend->speed_mps,
              blend->stride_length_m());
  if (!args.out_json.empty()) {
    gait::GaitSet out;
    if (Status st = out.Add(gait::GaitModel::FromSeries(args.name, set->space, *blend)); !st) return Fail(st.error());
    if (Status st = gait::WriteGaitSet(args.out_json, out); !st) return Fail(st.error());
  }
  if (!args.out_bvh.empty() || !args.out_gltf.empty()) {
    gait::GaitSamplingOptions so;
    so.cycles = args.cycles;
    so.fps = args.fps;
    // The motion `check` judges: with the feet cleaned (the default, as `check`), or raw.
    motion::Motion out;
    if (args.feet == "raw") {
      Expected<motion::Motion> m = gait::SampleGait(*blend, *set->space, so);
      if (!m) return Fail(args.set + ": " + m.error());
      out = std::move(m).value();
    } else {
      Expected<controllers::Subject> subject = controllers::Subject::FromSet(*set, {}, args.set);
      if (!subject) return Fail(subject.error() + " (for --feet clean; --feet raw needs none)");
      Expected<std::vector<double>> w = subject->ParseWeights(args.weights);
      if (!w) return Fail(w.error());
      Expected<physics::JudgedMotion> m = subject->SampleJudged(*w, so);
      if (!m) return Fail(args.set + ": " + m.error());
      if (!m->why.empty()) std::fprintf(stderr, "blend: %s: the BVH holds the raw blend\n", m->why.c_str());
      out = std::move(m->motion);
    }
    if (!args.out_bvh.empty()) {
      if (Status st = motion::WriteMotion(args.out_bvh, out); !st) return Fail(st.error());
    }
    if (!args.out_gltf.empty()) {
      const motion::GltfAnimation animation{args.weights, &out.clip};
      if (Status st = motion::WriteGltfFile(args.out_gltf, out.skeleton, out.source.up, {&animation, 1}); !st) {
        return Fail(st.error());
      }
    }
  }
  return kExitOk;
}

}  // namespace

void RegisterBlend(CLI::App& app, Runner* run) {
  auto a = std::make_shared<BlendArgs>();
  CLI::App* sub = app.add_subcommand("blend", "Blend or extrapolate the gaits of a set: P = (1 - sum w) p_avg + sum w_i p_i");
  sub->add_option("set", a->set, "Gait set JSON")->required();
  sub->add_option("--weights", a->weights, "NAME=W,... (missing gaits weigh 0; sum > 1 or w < 0 extrapolates)")->required();
  sub->add_option("-o,--output", a->out_json, "Write the blend as a one-gait set");
  sub->add_option("--name", a->name, "Name of the blended gait in --output")->capture_default_str();
  sub->add_option("--bvh", a->out_bvh, "Write the blend as BVH (source skeleton and conventions)");
  sub->add_option("--gltf", a->out_gltf,
                  "Write the blend as glTF 2.0 (OUT.glb: skinned skeleton, one animation; metres, Y up; as --bvh)");
  sub->add_option("--cycles", a->cycles, "Strides in the BVH")->capture_default_str()->check(CLI::Range(1, 10000));
  sub->add_option("--fps", a->fps, "Frames per second of the BVH")->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  sub->add_option("--feet", a->feet, "clean: the BVH holds the motion `check` judges (feet planted by leg IK); raw: the blend as fitted")
      ->capture_default_str()
      ->check(CLI::IsMember({"clean", "raw"}));
  sub->callback([a, run] { *run = [a] { return RunBlend(*a); }; });
}

}  // namespace gaitspace::cli
