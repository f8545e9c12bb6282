// WalkSegment: the stretch of a clip that a gait model is fitted on: steady, straight walking,
// trimmed to whole strides, with its canonical frame and mean speed (DESIGN §3).
//
// Rule: the body root's horizontal velocity is averaged over one stride (centred window), which
// removes the within-stride sway. A frame is steady when that speed is within
// speed_tolerance of the clip's median walking speed; the segment is the longest run of steady
// frames whose heading (direction of that velocity) spans at most heading_tolerance_deg. The
// run is widened by half a stride on each side (the averaging window), then trimmed to whole
// strides about its centre. Real clips start, stop and some turn; those parts fall outside.
// Heading, speed and origin come from whole strides only, so they do not depend on the phase
// at which the segment starts.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/posture_space.h"
#include "gaitspace/motion/motion.h"

namespace gaitspace::gait {

struct WalkSegmentOptions {
  double speed_tolerance = 0.2;         // relative, in (0, 1)
  double heading_tolerance_deg = 20.0;  // total heading range allowed, in (0, 180]
  int min_cycles = 2;                   // fewer whole strides is an error
  // Frames [first, last) given by the user instead of the search; still trimmed to whole strides.
  std::optional<std::pair<int, int>> frames;
  // A heading (world yaw, rad) to use instead of the direction of the displacement: a clip
  // walking in place has no displacement to take it from (gait_cycles.h gives the body's).
  std::optional<double> heading_yaw;
  bool IsValid(std::string* error) const;
};

struct WalkSegment {
  int first_frame = 0;
  int num_frames = 0;   // covers num_cycles strides: num_frames ~ num_cycles * period / dt
  int num_cycles = 0;
  double period_s = 0.0;
  double speed_mps = 0.0;  // displacement over exactly num_cycles strides / their duration
  bool in_place = false;  // the clip's root did not travel; its travel came from the feet
  bool loop = false;      // the clip is a seamless loop of num_cycles strides (frames wrap)
  // Heading +X along that displacement (or heading_yaw); origin such that the body root's x - v t (t from
  // first_frame) and y have zero mean over the segment.
  CanonicalFrame frame;
};

// `body_root`: the joint carrying the root motion (BodyMeasures::body_root); `period_s`: the
// stride period (EstimateStridePeriod). Errors name the clip frames examined.
Expected<WalkSegment> FindWalkSegment(const motion::Motion& motion, int body_root, double period_s,
                                      const WalkSegmentOptions& options = {});

}  // namespace gaitspace::gait
