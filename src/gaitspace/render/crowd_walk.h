// CrowdWalk: a crowd of walkers for the screen. N characters on a few blends of a gait set
// (each blend one shared series of gait::CrowdPoseEvaluator: 24 bytes per character), laid out
// in a block of rows and files on the floor, each from its own start phase; at time t every
// character's pose is the crowd evaluator's at phase_0 + f t, its joints placed by
// gait::CrowdJoints, and drawn as bones (instanced_bones.h), coloured by blend. The block keeps
// together: a character that walks more than half the block's depth ahead of the crowd's middle
// (the mean travel) is moved back by the depth, and one that falls behind forward.
// Deterministic for the same set, blends, options and t.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/crowd_joints.h"
#include "gaitspace/gait/crowd_pose.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/render/instanced_bones.h"

namespace gaitspace::render {

struct CrowdWalkOptions {
  int characters = 100;
  double spacing_m = 1.2;      // between neighbouring rows (sideways); files are 1.5x as far apart
  double floor_z_m = 0.0;      // the floor's height in the world (the humanoid's floor_height_m)
  // 0: the block is centred on the walk's line (y = 0); > 0: it walks beside it, its nearest
  // row this far to the right (-y), so that a walker on y = 0 (the humanoid) walks clear.
  double beside_m = 0.0;
  double bone_radius_m = 0.04;
  unsigned seed = 1;           // start phases and the blends' order over the characters
  bool IsValid(std::string* error) const;  // characters in [1, kMaxCharacters], sizes > 0
  static constexpr int kMaxCharacters = 100000;
};

class CrowdWalk {
 public:
  // blends: weight vectors in the set's order (at least one); character c walks blend
  // (c + seed) mod B. Errors: invalid options, no blends, a blend the crowd evaluator refuses
  // (wrong size, not finite, not a walk), a set it cannot evaluate.
  static Expected<CrowdWalk> Create(const gait::GaitSet& set, const std::vector<std::vector<double>>& blends,
                                    const CrowdWalkOptions& options);

  // Everyone's bones at time t_s (>= 0), one per joint below the body root, into *bones.
  // Errors: a pose that is not finite (a blend too far outside the set).
  Status Bones(double t_s, std::vector<BoneInstance>* bones);
  // The crowd's middle at t_s, at hip height (for the camera), and the block's larger side (m).
  Eigen::Vector3d Centre(double t_s) const;
  double extent_m() const { return depth_m_ > width_m_ ? depth_m_ : width_m_; }

  int num_characters() const { return crowd_.num_characters(); }
  int num_blends() const { return num_blends_; }
  const gait::CrowdPoseEvaluator& crowd() const { return crowd_; }
  // The last Bones call's time in the evaluator and in the joints and bones (ms).
  double evaluate_ms() const { return evaluate_ms_; }
  double bones_ms() const { return bones_ms_; }

 private:
  CrowdWalk(gait::CrowdPoseEvaluator crowd, gait::CrowdJoints joints)
      : crowd_(std::move(crowd)), joints_(std::move(joints)) {}

  gait::CrowdPoseEvaluator crowd_;
  gait::CrowdJoints joints_;
  CrowdWalkOptions options_;
  int num_blends_ = 0;
  std::vector<int> blend_of_;        // (num_characters)
  std::vector<double> start_phase_;  // (num_characters)
  std::vector<Eigen::Vector2d> start_xy_;  // (num_characters): place in the block at t = 0
  double depth_m_ = 0, width_m_ = 0, hip_height_m_ = 0.9;
  double mean_speed_mps_ = 0;  // of the characters: the block's middle moves at it
  std::vector<double> phases_;
  std::vector<float> rotations_, roots_, angles_, positions_;
  double evaluate_ms_ = 0, bones_ms_ = 0;
};

}  // namespace gaitspace::render
