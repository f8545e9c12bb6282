// Implausible edits of a real walk, for the verdict's calibration (DESIGN §4): each keeps the
// rest of the motion as it is, so the physics, not the look, must give it away.
#pragma once

#include "gaitspace/motion/motion.h"

namespace gaitspace::testing {

// Played `factor` times faster (the frame time divided by factor).
motion::Motion TimeScaled(const motion::Motion& m, double factor);
// The body root moved `dz_m` metres up (down if negative) in the world, the legs unchanged.
motion::Motion RootRaised(const motion::Motion& m, double dz_m);
// The body root's horizontal travel from the first frame scaled by `factor`, the legs
// unchanged (so the feet skate).
motion::Motion RootTravelScaled(const motion::Motion& m, double factor);

// One leg's rotations (the second foot MeasureBody finds, from its leaf up to, not including,
// the pelvis) taken `frames` later, `frames` earlier where that passes the clip's end: with half
// a stride, the legs swing in phase (both up, both down) while the root moves as recorded.
motion::Motion LegShifted(const motion::Motion& m, int frames);
// Both legs' rotations held at the first frame's while the root moves as recorded: the body
// glides on frozen legs.
motion::Motion LegsFrozen(const motion::Motion& m);

// Root motion removed, as game engines expect: the body root's horizontal position held at its
// first frame's (the height and the legs unchanged), so the stance feet slide backward.
motion::Motion InPlace(const motion::Motion& m);
// One authored loop made from a take, as animators do: frames [first, first + count) (one
// stride), the last `blend` of them cross-faded (smoothstep) into the frames one stride earlier (rotations
// by wrapped difference, the root carried on by the stride's own travel), the last frame
// becoming frame first - 1, so that frame `first` follows it. Needs first >= blend.
motion::Motion AuthoredLoop(const motion::Motion& m, int first, int count, int blend);

}  // namespace gaitspace::testing
