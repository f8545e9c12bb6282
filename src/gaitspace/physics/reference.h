// Reference: the motion the physics tiers judge, sampled at the simulation rate as MuJoCo
// coordinates with velocities and accelerations (DESIGN §4).
//
// From a gait model (or a blend: any PostureSeries): N strides of p(f t) with the root
// advancing at the model's speed, exact at every sample. From a raw clip: its steady walking
// segment (gait/walk_segment.h) in posture coordinates (smooth: rotation vectors about each
// joint's mean), smoothed by a Gaussian of `smoothing_s` (mocap noise would otherwise dominate
// second derivatives of 30 fps data) and interpolated by natural cubic splines (C2), then read
// at the simulation rate. Both are expressed in the walk's canonical frame (heading +X,
// heights unchanged).
// Velocities and accelerations are central differences of the pose function (analytic for a
// model, the spline for a clip) on the configuration manifold (mj_differentiatePos), step
// h = 0.5 ms: the truncation error is O(h^2), about 1e-7 of the values.
// A pose that evaluates to NaN or infinity is stored as it is (the check reports the reference
// as numerically unstable instead of judging it).
// Heights are kept as the motion has them: the humanoid's soles were fitted on the floor by
// BuildHumanoid, so a motion that floats or sinks shows in the metrics instead of being moved
// back onto the floor.
#pragma once

#include <string>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "gaitspace/base/expected.h"
#include "gaitspace/gait/posture_series.h"
#include "gaitspace/gait/posture_space.h"
#include "gaitspace/gait/gait_cycles.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/physics/humanoid.h"

namespace gaitspace::physics {

struct ReferenceOptions {
  double dt_s = 0.001;        // sample interval (the simulation timestep), in (0, 0.1]
  int cycles = 10;            // strides of a gait model; a clip gives at most this many, >= 1
  double smoothing_s = 0.02;  // clips: Gaussian sigma, in [0, 0.5]; 0 interpolates the raw data
  gait::GaitCycleOptions cycle;  // clips: how the gait is found (gait_cycles.h)
  bool IsValid(std::string* error) const;
};

struct Reference {
  double dt_s = 0;
  int num_frames = 0;
  Eigen::MatrixXd qpos;  // (nq x num_frames)
  Eigen::MatrixXd qvel;  // (nv x num_frames)
  Eigen::MatrixXd qacc;  // (nv x num_frames)
  double speed_mps = 0;  // mean forward speed
  double frequency_hz = 0;  // strides per second
  std::string gait_rule;    // clips: how the judged frames were chosen (GaitCycles::rule)
  double duration_s() const { return (num_frames - 1) * dt_s; }
  // Frames whose qpos, qvel or qacc hold a NaN or infinity.
  int NonFiniteFrames() const;
};

// N strides of a gait (or blend) on `space`'s skeleton, which must be the humanoid's.
Expected<Reference> ReferenceFromGait(const Humanoid& humanoid, const mjModel* m, const gait::PostureSeries& series,
                                      const gait::PostureSpace& space, const ReferenceOptions& options);

// The steady walking segment of a raw clip (SI motion on the humanoid's skeleton); a clip with
// no gait, the whole clip (gait::FindGaitCyclesOrWholeClip with options.cycle). The second form
// takes the clip's gait as found already (by that call: a caller that analysed the clip once).
Expected<Reference> ReferenceFromClip(const Humanoid& humanoid, const mjModel* m, const motion::Motion& clip,
                                      const ReferenceOptions& options);
Expected<Reference> ReferenceFromClip(const Humanoid& humanoid, const mjModel* m, const motion::Motion& clip,
                                      const gait::GaitCycles& cycles, const ReferenceOptions& options);

}  // namespace gaitspace::physics
