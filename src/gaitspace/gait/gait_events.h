// Gait events read off each foot's own motion, for any rig and frame rate (docs/gait_events.md).
//
// Rule (coordinate method, Zeni, Richards & Higginson 2008, in the body's own heading frame):
//  - Heading: the horizontal normal of the hip line (the first joint on each leg chain at least
//    3 % of stature from the pelvis), low-passed over `heading_smoothing_s`; its sign (which way
//    is forward) is fixed once per clip, so that the swinging foot moves forward relative to the
//    pelvis while it is raised. The body cannot turn its hips round, so the heading is
//    continuous through turns, turn-arounds and standing, and needs no root travel (in place).
//  - Reach: each ankle's horizontal offset from the pelvis along the heading, low-passed over
//    `smoothing_s` (mocap jitter per frame grows with the frame rate).
//  - Heel strike: a local maximum of the reach, toe-off a local minimum, kept only where the
//    reach swings by at least `min_step_fraction` of stature on both sides (a zig-zag with that
//    hysteresis: a real step, not standing sway). The frame of an event is refined to sub-frame
//    precision by a parabola through three samples.
//  - Contact: the foot's lowest point (ankle to foot leaf) within `contact_height_fraction` of
//    stature of its own 5th-percentile height. Planted: in contact and that point slower than
//    `planted_speed_fraction` statures per second; a frame with neither foot planted is flight.
//    Height alone misses a jog's flight (its feet stay within a few centimetres of the floor:
//    the walker's jog read 0 % flight, true 16 %), and no height band separates it from real
//    walks (at 1 % of stature they read up to 26 % false flight). By speed, at 0.6 statures/s
//    (about a walk's own pace), the jog reads 11 %, the walker's run 20-23 %, real walks at most
//    0.6 % (43 shared takes; 1.1 % at 0.4 statures/s, 0.3 % at 0.8, where the jog reads 9 %).
// Left is the foot whose mean lateral offset from the pelvis is on the left of the heading.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gaitspace/base/expected.h"
#include "gaitspace/motion/motion.h"

namespace gaitspace::gait {

struct GaitEventOptions {
  double smoothing_s = 0.04;               // Gaussian sigma of the reach and height filter, s
  double heading_smoothing_s = 0.25;       // Gaussian sigma of the hip-line filter, s
  double min_step_fraction = 0.06;         // reach swing of a step, fraction of stature
  double contact_height_fraction = 0.025;  // foot height above its low level that is contact
  double planted_speed_fraction = 0.6;     // statures per second below which a contact is planted
  bool IsValid(std::string* error) const;
};

struct FootEvents {
  int ankle = -1;  // joint indices: the heel-side joint and the foot's leaf
  int leaf = -1;
  std::vector<double> strikes;        // heel-strike frames (sub-frame), ascending
  std::vector<double> toe_offs;       // toe-off frames (sub-frame), ascending
  std::vector<double> reach_m;        // (num_frames) smoothed forward offset of the ankle from the pelvis
  std::vector<bool> contact;          // (num_frames)
  std::vector<bool> planted;          // (num_frames) in contact and slow (flight: neither foot)
  std::vector<Eigen::Vector2d> p_WL;  // (num_frames) horizontal world position of the foot's lowest point
  // (num_frames) horizontal world velocity of the joint that is lowest at that frame, m/s: a
  // central difference of that one joint (one-sided at the clip's ends), so that the lowest
  // point passing from the ball to the toe tip is no jump in velocity.
  std::vector<Eigen::Vector2d> v_WL;
};

struct GaitEvents {
  int num_frames = 0;
  double frame_time = 0;
  double stature_m = 0;
  int body_root = -1, pelvis = -1;
  std::vector<double> heading;        // (num_frames) world yaw of forward, rad, unwrapped
  std::vector<Eigen::Vector2d> p_WP;  // (num_frames) pelvis, horizontal, world
  std::array<FootEvents, 2> feet;     // [0] left, [1] right
};

// Errors: a clip without frames, no pelvis or two feet, or a foot without an ankle joint.
Expected<GaitEvents> DetectGaitEvents(const motion::Motion& motion, const GaitEventOptions& options = {});

// Gaussian low-pass of a sampled signal (edges: the kernel renormalised over the samples
// inside); sigma in samples, none below 0.5.
std::vector<double> GaussianSmooth(const std::vector<double>& x, double sigma);

}  // namespace gaitspace::gait
