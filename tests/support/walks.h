// The procedural walker's clips for tests, and frame ranges of a clip.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gaitspace/motion/motion.h"
#include "gaitspace/motion/procedural_walker.h"

namespace gaitspace::testing {

// motion::SynthesizeWalk with this style, length and rate (a failure is a test failure).
motion::Motion Walk(const motion::WalkStyle& style, int cycles, double fps, double stature_m = 1.75);
// The walker's named walking styles (motion::WalkStyleNames()), each with its style.
std::vector<std::pair<std::string, motion::WalkStyle>> WalkStyles();
// Frames [first, first + count) of a motion.
motion::Motion Frames(const motion::Motion& m, int first, int count);
// Distance between two gait phases on the unit circle, in strides (in [0, 0.5]).
double PhaseDistance(double a, double b);
// The walk with its first frame held `before` frames in front and its last `after` frames at
// the end: standing still around the walk.
motion::Motion StandAround(const motion::Motion& walk, int before, int after);

}  // namespace gaitspace::testing
