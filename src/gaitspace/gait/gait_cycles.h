// Finding the gait in any clip (docs/gait_events.md): the one detection `info`, `fit` and
// `check` share.
//
// 1. Seamless loop: a clip whose last frame equals its first (or would, one frame later) is an
//    authored loop. Its period is its length over the strides it holds (counted by 2. on the
//    loop played three times), and its seam (pose jump across the wrap) is measured.
// 2. Otherwise gait events (gait_events.h) give heel strikes; consecutive strikes of opposite
//    feet are steps. A segment is a run of steps whose duration is in [min_step_s, max_step_s]
//    and whose heading turns by at most max_step_turn_deg per step, where each stride (two
//    steps, so a limp's unequal steps are allowed) lasts within stride_tolerance of the previous
//    stride and its pelvis speed changes by at most stride_speed_tolerance (relative, or of 0.05
//    stature/s when slower) and its turn rate (of the stride-averaged heading) by at most
//    max_turn_rate_change_deg_s: a curve goes on, a turn-around ends the segment. Frames
//    between segments are left out with a reason (standing: no step; turning: the heading
//    swings; irregular steps: a stop, a start or a change of pace).
// 3. Rule: the segment with the most whole strides, then the straighter one, then the earlier;
//    or the `segment`-th found (1-based). Its frames, widened by one step on each side (steady
//    walking runs up to the first strike's previous step) and to the clip's ends when within half
//    a step of them, are cut into whole strides by
//    FindWalkSegment at the segment's own period (strike to strike).
//    A travelling segment whose heading turns by more than segment.heading_tolerance_deg is a
//    curve: the clip is straightened along its stride-averaged path (GaitCycles::carried)
//    and cut from that, so a curved walk is still one gait.
// 4. In place: the root's speed below in_place_ratio of the stance feet's backward speed
//    relative to the pelvis (mean over the frames of the planted foot's, which is the pelvis's
//    own velocity). The clip is then given, frame by frame, the travel the planted feet say
//    (GaitCycles::carried), scaled to `speed_mps` if given, and cut from that.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/gait_events.h"
#include "gaitspace/gait/walk_segment.h"
#include "gaitspace/motion/motion.h"

namespace gaitspace::gait {

struct GaitCycleOptions {
  WalkSegmentOptions segment;  // heading tolerance, frames, min_cycles (heading_yaw is set here)
  GaitEventOptions events;
  int segment_index = 0;            // 0: by the rule; k >= 1: the k-th segment found
  std::optional<double> speed_mps;  // an in-place clip's walking speed (default: the feet's)
  double min_step_s = 0.2, max_step_s = 1.6;
  double stride_tolerance = 0.5;             // relative change of stride duration between strides
  double stride_speed_tolerance = 0.4;       // relative change of stride speed between strides
  double max_step_turn_deg = 60.0;           // heading change within one step
  double max_turn_rate_change_deg_s = 45.0;  // change of turn rate from one stride to the next
  double in_place_ratio = 0.25;
  double seam_tolerance = 0.5;  // loop seam: pose jump over the median frame-to-frame change
  bool IsValid(std::string* error) const;
};

// One segment of steady steps found in the clip.
struct GaitSegmentInfo {
  double first_strike = 0, last_strike = 0;  // frames (sub-frame) of its first and last strikes
  int num_steps = 0;
  int num_strides = 0;     // whole strides between its strikes
  double period_s = 0;     // stride period: strike-to-strike time / strides (2 steps a stride)
  double speed_mps = 0;    // pelvis speed over the segment
  double turn_deg = 0;     // heading range over the segment
  double duty_factor = 0;  // mean fraction of the segment each foot is in contact
};

// Frames of the clip left out of every segment, and why.
struct LeftOutPart {
  int first_frame = 0, last_frame = 0;  // inclusive
  std::string why;
};

// A gait with at least this fraction of frames in flight (neither foot planted) is a run.
inline constexpr double kRunFlightFraction = 0.02;

struct GaitCycles {
  WalkSegment segment;                    // the chosen one, in whole strides
  std::vector<GaitSegmentInfo> segments;  // every segment found, in clip order
  int chosen = -1;                        // index into segments (-1 for a loop)
  std::vector<LeftOutPart> left_out;
  std::string rule;             // one line: how the segment was chosen
  double loop_frames = 0;       // length of one loop in frames (sub-frame; loops only)
  double seam_jump = 0;         // loop seam pose jump / median frame change
  double feet_speed_mps = 0;    // stance feet's backward speed relative to the pelvis
  int num_strikes[2] = {0, 0};  // left, right
  // Every left heel strike of the clip (frames, sub-frame, ascending; empty for a loop, whose
  // frames are one play repeated): a fit puts each stride on its own phase interval with them.
  std::vector<double> left_strikes;
  // Over the gait's frames (a loop's, one play): the mean fraction each foot is in contact, and
  // the fraction with neither foot planted (a run's flight; a walk has none but mocap noise).
  double duty_factor = 0, flight_fraction = 0;
  bool IsRun() const { return flight_fraction >= kRunFlightFraction; }
  // The clip as its gait is read, when that is not the clip itself: carried along a straight
  // line (a curve, straightened) or given the travel its planted feet say (in place). Fit and
  // judge this motion when it is set; `segment`'s frames index both.
  std::optional<motion::Motion> carried;
  bool straightened = false;     // `carried` is the clip straightened
  double turn_rate_deg_s = 0;    // of the straightened segment
  double own_root_speed_mps = 0;  // in place: the root's own speed, before the feet's travel
  // The motion `segment` describes: `carried`, or the clip itself.
  const motion::Motion& Source(const motion::Motion& clip) const { return carried ? *carried : clip; }
};

// Errors: bad options, no pelvis and feet, or no segment of at least min_cycles strides (the
// message says what the clip's parts were).
Expected<GaitCycles> FindGaitCycles(const motion::Motion& motion, const GaitCycleOptions& options = {});

// For judging a motion rather than fitting a gait: FindGaitCycles, or where the clip has a body
// but no gait (standing, legs that do not step, steps too irregular), the whole clip as one
// segment of one "stride" (its duration), heading and speed from the body root's displacement,
// `rule` saying why ("no gait: ..."). A clip with no steps can still be judged physically.
// Errors: those of FindGaitCycles that are not "no gait" (bad options, no pelvis and feet),
// fewer than 2 frames, or an explicit --segment.
Expected<GaitCycles> FindGaitCyclesOrWholeClip(const motion::Motion& motion, const GaitCycleOptions& options = {});

}  // namespace gaitspace::gait
