// Writes the calibration edits (edits.h) of a clip as BVH, for scripts/calibrate.py:
//   make_edits CLIP.bvh DIR  ->  DIR/STEM_fast2x.bvh, _raised15cm, _lowered10cm, _travel1.6x,
//   _inphase (one leg half a stride on), _frozenlegs, _inplace
#include <cmath>
#include <filesystem>
#include <iostream>

#include "edits.h"
#include "gaitspace/gait/gait_cycles.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: make_edits CLIP.bvh DIR\n";
    return 2;
  }
  using namespace gaitspace;
  Expected<motion::Motion> m = motion::ReadMotion(argv[1]);
  if (!m) {
    std::cerr << m.error() << "\n";
    return 2;
  }
  Expected<gait::GaitCycles> cycles = gait::FindGaitCycles(*m);
  if (!cycles) {
    std::cerr << argv[1] << ": " << cycles.error() << "\n";
    return 2;
  }
  const int half_stride = static_cast<int>(std::lround(0.5 * cycles->segment.period_s / m->clip.frame_time));
  const std::string base = (std::filesystem::path(argv[2]) / std::filesystem::path(argv[1]).stem()).string();
  const std::pair<const char*, motion::Motion> edits[] = {
      {"_fast2x.bvh", testing::TimeScaled(*m, 2.0)},
      {"_raised15cm.bvh", testing::RootRaised(*m, 0.15)},
      {"_lowered10cm.bvh", testing::RootRaised(*m, -0.10)},
      {"_travel1.6x.bvh", testing::RootTravelScaled(*m, 1.6)},
      {"_inphase.bvh", testing::LegShifted(*m, half_stride)},
      {"_frozenlegs.bvh", testing::LegsFrozen(*m)},
      {"_inplace.bvh", testing::InPlace(*m)},
  };
  for (const auto& [suffix, edit] : edits) {
    if (Status st = motion::WriteMotion(base + suffix, edit); !st) {
      std::cerr << st.error() << "\n";
      return 2;
    }
  }
  return 0;
}
