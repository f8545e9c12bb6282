// Body measures read off a clip's forward kinematics in world coordinates (Z up).
//
// The body is the subtree of the joint whose position channels carry the root motion (a
// static node above it, as some rigs have, is not part of the body).
// Standing height is estimated from the pelvis: the pelvis is the nearest common ancestor of
// the two lowest leaf nodes (the feet), its height above the floor is taken as the median over
// frames, and the hip-joint height of an adult is 0.530 of stature (Drillis, Contini & Bluestein
// 1964, "Body segment parameters", their segment-length table). The floor is the 2nd
// percentile over frames of the lowest joint or end site. This ignores where a rig's head
// chain ends (many rigs stop at the skull base, some at the crown).
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "gaitspace/motion/bvh_document.h"

namespace gaitspace::motion {

struct BodyMeasures {
  int body_root = -1;             // the joint carrying the root motion; the body is its subtree
  int pelvis = -1;                // joint index, -1 if no two leaves were found
  std::vector<int> feet;          // the two lowest leaves (end sites or childless joints)
  double floor_height = 0.0;      // world Z of the floor
  double pelvis_height = 0.0;     // median pelvis height above the floor
  double standing_height = 0.0;   // pelvis_height / 0.530, or the joint spread if no pelvis
  double vertical_spread = 0.0;   // median over frames of (highest - lowest joint) in Z
  int frames_used = 0;
};

// Measures a clip whose rotations are in radians; lengths are in whatever unit the document
// uses (the result is in that unit). X_WS places the roots. Uses at most `max_frames` frames,
// evenly spaced; a clip without frames is measured in its rest pose.
BodyMeasures MeasureBody(const BvhDocument& doc, const Eigen::Isometry3d& X_WS, int max_frames = 256);

}  // namespace gaitspace::motion
