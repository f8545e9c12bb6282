// Editing a clip's root motion: the body root moved rigidly in the world, frame by frame, the
// rest of the body following it (its joints are the root's descendants).
#pragma once

#include <span>

#include <Eigen/Geometry>

#include "gaitspace/base/expected.h"
#include "gaitspace/motion/motion.h"

namespace gaitspace::motion {

// The motion with the body root's world pose in frame f replaced by T_W[f] * (its pose), T_W:
// (num_frames) world transforms. The body root needs three position and three rotation
// channels (else an error naming it); rotation channels stay continuous over the frames.
Expected<Motion> TransformBodyRoot(const Motion& motion, int body_root, std::span<const Eigen::Isometry3d> T_W);

}  // namespace gaitspace::motion
