// Test data generator: the same motion on other joint layouts, channel orders, units and up
// axes, with identical world motion. Stands in for walks of other rigs (CMU-style 31 joints
// with ZYX channels at 120 fps; 19-joint rigs with ZXY channels at 100 fps) in tests.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "gaitspace/base/expected.h"
#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/motion.h"

namespace gaitspace::testing {

// Inserts joint `name` halfway along the bone into `child` (zero rotation, 3 rotation
// channels in `order`). World positions of every existing node are unchanged.
motion::Motion SplitBone(const motion::Motion& in, const std::string& child, const std::string& name,
                         const motion::EulerOrder& order);
// Adds a leaf joint with zero rotation and an End Site under `parent`; an End Site that
// `parent` had is removed.
motion::Motion AddLeaf(const motion::Motion& in, const std::string& parent, const std::string& name,
                       const Eigen::Vector3d& offset, const motion::EulerOrder& order);
// Replaces joint `name` and its subtree by an End Site at the joint's position, or with its
// offset scaled by `offset_scale` (0: at the parent, a bone of zero length).
motion::Motion PruneToEndSite(const motion::Motion& in, const std::string& name, double offset_scale = 1.0);
// Re-expresses every joint's rotation channels in `order` (joints with three rotations).
motion::Motion SetRotationOrder(const motion::Motion& in, const motion::EulerOrder& order);

// The same motion turning from `start_s` on: the whole body's path (root position and heading)
// rotates about the world vertical through the root's position at start_s, at `yaw_rate_rad_s`
// (a left turn for > 0). The first joint must carry three position and three rotation channels.
motion::Motion AddTurn(const motion::Motion& in, double start_s, double yaw_rate_rad_s);

// A straight walk bent along a path that turns by yaw(t) (rad, left for > 0, yaw(0) = 0):
// frame f's whole body carried rigidly from the straight line to the path at the same distance
// walked, turned by yaw(t). `heading_yaw` is the walk's world heading (the walker's: -pi/2), the
// root's travel along it the distance walked. The inverse of what gait_cycles straightens.
motion::Motion Bent(const motion::Motion& in, double heading_yaw, const std::function<double(double)>& yaw);
// Bent into a circle: yaw(t) = yaw_rate t.
motion::Motion Curved(const motion::Motion& in, double heading_yaw, double yaw_rate_rad_s);

// The procedural walker's motion re-rigged CMU-style: 31 joints (LHipJoint, LowerBack,
// Neck1, finger and thumb joints added), ZYX channels, CMU units, Y up. `walk` must be the
// walker's output (21-joint rig).
motion::Motion CmuLikeRig(const motion::Motion& walk);
// The walker re-rigged to 19 joints (no toe joints), ZXY channels, metres, Z up.
motion::Motion NineteenJointRig(const motion::Motion& walk);
// Both re-rigs of the walker's `walk`: {CmuLikeRig, NineteenJointRig}.
std::vector<motion::Motion> OtherRigs(const motion::Motion& walk);

}  // namespace gaitspace::testing
