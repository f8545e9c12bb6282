// Test data generator: a gait set on a small rig with every posture block kind (a
// three-rotation joint with static position channels, a one- and a two-rotation joint whose
// channels are plain angles), random reference rotations, and hand-made gaits with harmonics
// 1..num_harmonics whose amplitudes carry rotations beyond pi. For evaluators that must handle
// any rig (crowd_pose_test, crowd_joints_test).
#pragma once

#include "gaitspace/gait/gait_set.h"

namespace gaitspace::testing {

// 6 joints (Root, Spine, Knee, Elbow, Wrist, Wrist_End), 3 gaits; failures are test failures.
gait::GaitSet SyntheticGaitSet(int num_harmonics, unsigned seed);

}  // namespace gaitspace::testing
