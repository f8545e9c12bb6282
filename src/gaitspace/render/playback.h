// Playback: putting a figure in the pose of a reference or of a recorded simulation at a time,
// for display (renderer and viewer).
#pragma once

#include <vector>

#include <mujoco/mujoco.h>

#include "gaitspace/physics/reference.h"
#include "gaitspace/render/tracked_motion.h"

namespace gaitspace::render {

// The reference pose at time t (the nearest sample; t wraps around the reference's duration, so
// a walk repeats), moved sideways by offset_y_m; qvel and qacc set from the reference too (for
// the dynamic ZMP); runs mj_kinematics and mj_comPos (subtree centres of mass), no contacts.
void ShowReference(const mjModel* m, const physics::Reference& reference, double t, double offset_y_m, mjData* d);

// The last frame at or before t (the first if t precedes it, the last past the end); null if
// there are none. Frames must be in time order.
const SimFrame* FrameAt(const std::vector<SimFrame>& frames, double t);

// The frame moved sideways by offset_y_m, replayed by ApplySimFrame (contacts current).
void ShowSimFrame(const mjModel* m, const SimFrame& frame, double offset_y_m, mjData* d);

}  // namespace gaitspace::render
