// The gait runtime on its own (issue 15): linked against gaitspace_gait_runtime only, no Ceres
// and no MuJoCo (the ctest checks the binary's libraries too), it reads a gait set, blends it
// and writes the blend as BVH, as an engine that only plays gaits would.
//
// Usage: runtime_blend SET.json NAME=W,... OUT.bvh   (exit 0 written, 2 bad input)
#include <cstdio>
#include <string>

#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_sampling.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/motion/bvh_writer.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: runtime_blend SET.json NAME=W,... OUT.bvh\n");
    return 2;
  }
  using namespace gaitspace;
  Expected<gait::GaitSet> set = gait::ReadGaitSet(argv[1]);
  if (!set) return std::fprintf(stderr, "%s\n", set.error().c_str()), 2;
  Expected<std::vector<gait::GaitWeight>> w = gait::ParseWeights(argv[2]);
  if (!w) return std::fprintf(stderr, "%s\n", w.error().c_str()), 2;
  Expected<gait::PostureSeries> blend = gait::BlendGaits(*set, *w);
  if (!blend) return std::fprintf(stderr, "%s: %s\n", argv[1], blend.error().c_str()), 2;
  Expected<motion::Motion> m = gait::SampleGait(*blend, *set->space, {});
  if (!m) return std::fprintf(stderr, "%s\n", m.error().c_str()), 2;
  if (Status st = motion::WriteMotion(argv[3], *m); !st) return std::fprintf(stderr, "%s\n", st.error().c_str()), 2;
  std::printf("%s: period %.3f s, speed %.3f m/s\n", argv[3], blend->period_s(), blend->speed_mps);
  return 0;
}
