// Support polygon: the convex hull, in the floor plane, of the sole points (humanoid.h's sole box
// corners) that lie within a contact band of the floor. The centre of pressure of any set of
// non-negative contact forces lies inside it, so a CoM or ZMP outside it means the feet alone
// cannot balance the body (Vukobratovic's ZMP criterion).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "gaitspace/physics/humanoid.h"

namespace gaitspace::physics {

inline constexpr double kSupportBandM = 0.02;  // sole points this close to the floor support the body

// Counter-clockwise hull vertices (x, y) of the supporting sole points of the state `d`
// (kinematics current); empty when no point is in the band, 1 or 2 points for degenerate sets.
std::vector<Eigen::Vector2d> SupportPolygon(const physics::Humanoid& humanoid, const mjData* d,
                                            double band_m = kSupportBandM);

// Convex hull of points in the plane (Andrew's monotone chain), counter-clockwise, no repeated
// or collinear vertices.
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points);

}  // namespace gaitspace::physics
