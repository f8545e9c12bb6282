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

}  // namespace gaitspace::testing
