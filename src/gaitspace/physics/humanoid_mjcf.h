// The humanoid's MJCF document (BuildHumanoid's last phase, humanoid.h; issue 15: MJCF writing
// in its own file). One body per skeleton joint that moves, in depth-first order (MuJoCo's body
// order): a free joint at the root, ball or hinge joints below it as the BVH channels say,
// capsules along the bones (a sphere where there is none), the fitted sole boxes as the only
// geoms that touch the floor, sites at the end sites. Each body's inertia is that of its
// capsules (or its sole boxes, by volume) carrying the body's share of its segment's mass.
// Numbers are written with 17 significant digits, so the model is the humanoid exactly.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "gaitspace/physics/humanoid.h"

namespace gaitspace::physics {

// What BuildHumanoid knows of the skeleton's bodies besides the Humanoid itself.
struct MjcfLayout {
  std::vector<Eigen::Isometry3d> X_WJ0;       // (num_joints) world pose of each joint in the first sample
  std::vector<std::vector<int>> children;     // (num_joints) each joint's children that are in the body
  std::vector<int> body_of;                   // (num_joints) each joint's MuJoCo body, -1 for none
  std::map<int, std::vector<SoleBox>> boxes;  // joint -> its sole boxes
  int body_root = -1;                         // the joint of the free root body
};

// Gives every end site its body (its parent's) and its site id, in the document's order.
void AssignSites(const MjcfLayout& layout, Humanoid* h);

// The document. `h` has its joints, bodies (with masses), feet and floor set, and AssignSites done.
std::string HumanoidMjcf(const Humanoid& h, const HumanoidOptions& options, const MjcfLayout& layout);

}  // namespace gaitspace::physics
