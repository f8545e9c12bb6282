// Foot contact read off kinematics alone, for the fit's fidelity figures (docs/fidelity.md).
//
// A foot point (an ankle or a toe joint, world Z up) is taken to be on the floor in the frames
// where it is within `tolerance_m` of its own lowest height over the frames. Rigs pivot the foot
// about joints a few centimetres above the sole, so each point is compared with itself, not with
// the floor. The physics tier measures contact at the soles of the humanoid instead.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace gaitspace::gait {

inline constexpr double kFootContactToleranceM = 0.02;

// Frames in which a point with path `p_W` (3 x n) is on the floor, by the rule above.
std::vector<bool> FootContacts(const Eigen::Matrix3Xd& p_W, double tolerance_m = kFootContactToleranceM);

// Horizontal (XY) distance the point travels between consecutive frames that are both in
// contact: the foot skate, in metres. Zero for a point that stays put while on the floor.
double ContactTravel(const Eigen::Matrix3Xd& p_W, const std::vector<bool>& contact);

}  // namespace gaitspace::gait
