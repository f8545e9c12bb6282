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

#include "gaitspace/expected.h"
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
  double speed_mps = 0.0;  // the gait's walking speed: displacement over exactly num_cycles
                           // strides / their duration, or the stance feet's (in place)
  // The body root's own speed along the heading: postures are read with x - root_speed t
  // (PostureSpace::FromFrames) and played back with x + speed t. Equal to speed_mps unless the
  // clip walks in place (root travel removed), where it is ~0.
  double root_speed_mps = 0.0;
  bool in_place = false;  // the root does not travel; speed_mps comes from the feet
  // In place: (num_frames) forward travel the root lacks, metres from the segment's first frame,
  // as the planted feet say; empty otherwise. The gait's root goes x + added_travel.
  std::vector<double> added_travel_m;
  bool loop = false;      // the clip is a seamless loop of num_cycles strides (frames wrap)
  // Heading +X along that displacement (or heading_yaw); origin such that the body root's x - v t (t from
  // first_frame) and y have zero mean over the segment.
  CanonicalFrame frame;
};

// Postures of the segment's frames in `space` (same skeleton): FromFrames at the root's own
// speed, then, in place, the forward coordinate given the travel the feet say, so that it is
// x + added_travel - speed t like a travelling clip's. (num_frames x space.dimension()).
Eigen::MatrixXd SegmentPostures(const PostureSpace& space, const motion::Motion& motion, const WalkSegment& segment);

// `body_root`: the joint carrying the root motion (BodyMeasures::body_root); `period_s`: the
// stride period (EstimateStridePeriod). Errors name the clip frames examined.
Expected<WalkSegment> FindWalkSegment(const motion::Motion& motion, int body_root, double period_s,
                                      const WalkSegmentOptions& options = {});

}  // namespace gaitspace::gait
