// The zero-moment point (ZMP) of a displayed state: the point of the floor about which the
// ground's wrench on the body has no horizontal moment (Vukobratovic & Borovac 2004). On flat
// ground it is the centre of pressure; outside the support polygon it says the feet alone cannot
// produce the motion (a balance failure the viewer shows).
//
//   From the dynamics (a kinematic reference: qpos, qvel, qacc): the wrench the root would need
//   to move the body so, M(q) qacc + c(q, qvel) on the free root's dofs (mj_rne: gravity and
//   every link's inertia, angular momentum included), is what the ground must supply; its ZMP
//   follows from the force f and moment n about the root's anchor o:
//     p_x = o_x - (n_y + (o_z - h) f_x) / f_z,   p_y = o_y + (n_x - (o_z - h) f_y) / f_z.
//   None where f_z is below min_support_fraction of the body's weight (nothing can push).
//   From the contacts (a simulated state after mj_forward): the centre of pressure, the normal
//   forces' weighted mean of the contact points with the floor (world body geoms). With the
//   root assist on, the assist is not ground force, so this is the feet's share alone.
#pragma once

#include <optional>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

namespace gaitspace::physics {

inline constexpr double kMinSupportFraction = 0.05;

// `d` holds qpos, qvel and qacc (nothing else needed); overwrites its kinematics. The model's
// first joint must be the free root. floor_z: the floor's height.
std::optional<Eigen::Vector2d> DynamicZmp(const mjModel* m, mjData* d, double floor_z,
                                          double min_support_fraction = kMinSupportFraction);

// `d` after mj_forward (contacts and their forces current). None without a pushing contact.
std::optional<Eigen::Vector2d> ContactCentreOfPressure(const mjModel* m, const mjData* d);

}  // namespace gaitspace::physics
