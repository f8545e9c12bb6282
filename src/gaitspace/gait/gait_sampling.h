// Sampling a gait (a PostureSeries in its PostureSpace) into a clip: N strides at F frames per
// second with root translation, in the source skeleton's conventions, ready to write as BVH.
#pragma once

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/posture_series.h"
#include "gaitspace/gait/posture_space.h"
#include "gaitspace/motion/motion.h"

namespace gaitspace::gait {

struct GaitSamplingOptions {
  double fps = 30.0;        // in (0, 1000]
  int cycles = 4;           // whole strides, in [1, 10000]
  double start_phase = 0.0;  // phase of frame 0
  bool IsValid(std::string* error) const;
};

// frames = round(cycles * period * fps), frame k at time k / fps and phase
// start_phase + k f / fps: the clip loops (frame `frames` would repeat frame 0 moved one
// stride length along +X). Errors: invalid options, non-finite postures, more than 10^7 frames.
Expected<motion::Motion> SampleGait(const PostureSeries& series, const PostureSpace& space,
                                    const GaitSamplingOptions& options);

}  // namespace gaitspace::gait
