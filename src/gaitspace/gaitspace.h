// gaitspace's public API in one include (issue 17): every installed header. `cmake --install`
// puts them under <prefix>/include/gaitspace; the CMake package (find_package(gaitspace CONFIG):
// gaitspace::gaitspace) and gaitspace.pc put <prefix>/include and <prefix>/include/gaitspace on
// the include path, so that both "gaitspace/<floor>/..." and "controllers/...", "experiments/..."
// resolve. Headers not listed here are internals: not installed, and no public header includes
// one (tests/install checks both). docs/architecture.md ("Public API") says what each floor offers.
#pragma once

// Base
#include "gaitspace/base/expected.h"
#include "gaitspace/base/text_file.h"

// Motion: skeletons, clips, BVH, the procedural walker
#include "gaitspace/motion/bvh_document.h"
#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/bvh_writer.h"
#include "gaitspace/motion/clip.h"
#include "gaitspace/motion/conventions.h"
#include "gaitspace/motion/forward_kinematics.h"
#include "gaitspace/motion/gltf_writer.h"
#include "gaitspace/motion/motion.h"
#include "gaitspace/motion/procedural_walker.h"
#include "gaitspace/motion/skeleton.h"
#include "gaitspace/motion/walker_skeleton.h"

// Gait: cycles, fitting, gait sets, blending, sampling, crowds
#include "gaitspace/gait/crowd_joints.h"
#include "gaitspace/gait/crowd_pose.h"
#include "gaitspace/gait/fourier_fit.h"
#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_cycles.h"
#include "gaitspace/gait/gait_events.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/gait/gait_model.h"
#include "gaitspace/gait/gait_sampling.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/gait/posture_series.h"
#include "gaitspace/gait/posture_space.h"
#include "gaitspace/gait/walk_segment.h"

// Physics: humanoid, reference, clean-up, tiers, metrics, verdict
#include "gaitspace/physics/body_topology.h"
#include "gaitspace/physics/check.h"
#include "gaitspace/physics/contact_cleanup.h"
#include "gaitspace/physics/foot_fit.h"
#include "gaitspace/physics/humanoid.h"
#include "gaitspace/physics/inverse_dynamics.h"
#include "gaitspace/physics/judged_motion.h"
#include "gaitspace/physics/kinematic_metrics.h"
#include "gaitspace/physics/metrics.h"
#include "gaitspace/physics/nnls.h"
#include "gaitspace/physics/reference.h"
#include "gaitspace/physics/segment_table.h"
#include "gaitspace/physics/verdict.h"

// Controllers: the forward tier and the pipeline (Subject)
#include "controllers/balance_feedback_controller.h"
#include "controllers/controller.h"
#include "controllers/controller_registry.h"
#include "controllers/forward_check.h"
#include "controllers/forward_metrics.h"
#include "controllers/pd_controller.h"
#include "controllers/rollout.h"
#include "controllers/root_assist_controller.h"
#include "controllers/stable_pd_controller.h"
#include "controllers/subject.h"
#include "controllers/whole_body_controller.h"

// Experiments: weight shapes, sweeps, results
#include "experiments/limit_search.h"
#include "experiments/point_result.h"
#include "experiments/presets.h"
#include "experiments/results_csv.h"
#include "experiments/sweep.h"
#include "experiments/sweep_metadata.h"
#include "experiments/weight_sampler.h"
#include "experiments/weight_shape.h"
