// Phase alignment (DESIGN §3): per-gait eigenvectors have arbitrary sign and order, so phases
// "relative to PC1" do not make two gaits comparable. Every gait is shifted so that phase 0 is
// its left heel strike.
//
// Rule: the gait is sampled at 200 phases over one stride; the feet are the two lowest leaves on
// different legs (body_measures.h) and each foot's ankle is the first ancestor of the foot leaf
// whose lowest point over the stride is at least 2.5 % of the standing height above the floor
// (the heel-side joint, above any toe joint); left is the
// foot on the +Y side of the canonical frame (walking along +X, Z up). A heel strike is where
// the ankle's forward speed, in the world, falls through half the walking speed at the end of a
// swing: the first such crossing after the stride's peak ankle speed (mid-swing; a shuffling
// foot's stance may cross the threshold too, the swing peak is unambiguous), refined by
// bisection on the continuous series (speed by central differences), so the result does not
// depend on the sampling grid.
#pragma once

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/posture_series.h"
#include "gaitspace/gait/posture_space.h"

namespace gaitspace::gait {

struct HeelStrikes {
  double left_phase = 0;   // in [0, 1)
  double right_phase = 0;  // in [0, 1)
  int left_ankle = -1;     // joint indices
  int right_ankle = -1;
};

// Errors: no two feet found, or an ankle that never slows below half the walking speed.
Expected<HeelStrikes> FindHeelStrikes(const PostureSeries& series, const PostureSpace& space);

}  // namespace gaitspace::gait
