// Shared set-up for the physics tests: the procedural walker's humanoid, standing poses and
// hand-made references with known answers.
#pragma once

#include <gtest/gtest.h>

#include "gaitspace/gait/gait_blend.h"
#include "gaitspace/gait/gait_fit.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/procedural_walker.h"
#include "gaitspace/physics/check.h"
#include "gaitspace/physics/humanoid.h"
#include "gaitspace/physics/reference.h"

namespace gaitspace::physics::testing {

// Fails the test on any MuJoCo warning raised on `d`.
inline void ExpectNoWarnings(const mjData* d) {
  for (int i = 0; i < mjNWARNING; ++i) EXPECT_EQ(d->warning[i].number, 0) << "MuJoCo warning " << i;
}

struct Built {
  Humanoid humanoid;
  MjModelPtr model;
};

inline Built BuildOrDie(const motion::Motion& samples, const HumanoidOptions& options = {}) {
  std::vector<Eigen::Matrix3d> refs(static_cast<size_t>(samples.skeleton.num_joints()), Eigen::Matrix3d::Identity());
  Expected<Humanoid> h = BuildHumanoid(samples, refs, options);
  EXPECT_TRUE(h.ok()) << h.error();
  Expected<MjModelPtr> m = LoadModel(*h);
  EXPECT_TRUE(m.ok()) << m.error();
  return {std::move(h).value(), std::move(m).value()};
}

// Each clip fitted alone as one gait (`fit`'s defaults: 8 components, harmonics 1..3) into one
// set, the first clip's posture space shared; gait k is named names[k].
inline gait::GaitSet FitEachClipOrDie(const std::vector<std::string>& paths, const std::vector<std::string>& names) {
  gait::GaitSet set;
  for (size_t i = 0; i < paths.size(); ++i) {
    Expected<motion::Motion> m = motion::ReadMotion(paths[i]);
    EXPECT_TRUE(m.ok()) << m.error();
    if (!m) return set;
    gait::GaitFitOptions o;
    o.num_components = 8;
    o.harmonics = 3;
    o.name = names[i];
    o.space = set.space;
    const std::vector<const motion::Motion*> one = {&*m};
    Expected<gait::GaitModel> g = gait::FitGait(one, o);
    EXPECT_TRUE(g.ok()) << paths[i] << ": " << g.error();
    if (!g) return set;
    if (!set.space) set.space = g->space;
    EXPECT_TRUE(set.Add(std::move(g).value()).ok());
  }
  return set;
}

// The humanoid BuildSetHumanoid makes of a gait set, and its model (null when a step failed
// the test).
inline Built BodyOrDie(Expected<Humanoid> h) {
  EXPECT_TRUE(h.ok()) << h.error();
  if (!h) return {};
  Expected<MjModelPtr> m = LoadModel(*h);
  EXPECT_TRUE(m.ok()) << m.error();
  if (!m) return {};
  return {std::move(h).value(), std::move(m).value()};
}
inline Built BuildSetBodyOrDie(const gait::GaitSet& set) { return BodyOrDie(BuildSetHumanoid(set, {})); }

// The humanoid BuildClipHumanoid makes of a clip, and its model (null when a step failed).
inline Built BuildClipBodyOrDie(const motion::Motion& clip) { return BodyOrDie(BuildClipHumanoid(clip, {})); }

// A clip judged with the default options on the humanoid it builds (empty when a step failed).
inline CheckResult CheckClipOrDie(const motion::Motion& clip) {
  const Built b = BuildClipBodyOrDie(clip);
  if (!b.model) return CheckResult{};
  Expected<CheckResult> r = CheckClip(b.humanoid, b.model.get(), clip, {});
  EXPECT_TRUE(r.ok()) << r.error();
  return r.ok() ? std::move(r).value() : CheckResult{};
}

// One fitted gait as a set of one, the humanoid BuildSetHumanoid makes of it with its model,
// and the gait itself as a series (weight 1). `model` is null when a step failed the test.
struct BuiltGait {
  gait::GaitSet set;
  Built body;
  gait::PostureSeries series;
};

inline BuiltGait BuildGaitOrDie(gait::GaitModel gait) {
  BuiltGait out;
  out.set.space = gait.space;
  if (Status st = out.set.Add(std::move(gait)); !st) {
    ADD_FAILURE() << st.error();
    return out;
  }
  Built body = BuildSetBodyOrDie(out.set);
  if (!body.model) return out;
  Expected<gait::PostureSeries> series = gait::BlendGaits(out.set, std::vector<double>{1.0});
  EXPECT_TRUE(series.ok()) << series.error();
  if (!series) return out;
  out.body = std::move(body);
  out.series = std::move(series).value();
  return out;
}

// The walker standing in its rest pose (every rotation zero: legs straight, feet flat), the
// pelvis at the height that puts the lowest joint 4 cm above the floor, 5 identical frames.
inline motion::Motion StandingWalker() {
  motion::WalkOptions o;
  o.cycles = 1;
  o.fps = 30;
  motion::Motion m = *motion::SynthesizeWalk(o);
  m.clip.num_frames = 5;
  m.clip.values.assign(static_cast<size_t>(5 * m.clip.num_channels), 0.0);
  const motion::BodyMeasures rest = motion::MeasureBody({m.skeleton, m.clip}, m.X_WS());
  const int root = rest.body_root;
  const motion::Joint& j = m.skeleton.joint(root);
  const Eigen::Vector3d up_S = m.X_WS().linear().transpose() * Eigen::Vector3d::UnitZ();
  for (size_t k = 0; k < j.channels.size(); ++k) {
    if (motion::IsRotation(j.channels[k])) continue;
    const int axis = motion::ChannelAxis(j.channels[k]);
    for (int f = 0; f < 5; ++f) {
      m.clip.values[static_cast<size_t>(f * m.clip.num_channels + j.first_channel + static_cast<int>(k))] =
          (0.04 - rest.floor_height) * up_S[axis];
    }
  }
  return m;
}

// A reference holding one configuration still for `seconds`, optionally moving the whole body
// at `velocity` (world, m/s) with that velocity in qvel; speed_mps = |velocity|.
inline Reference HeldReference(const Humanoid& h, const mjModel* m, const motion::Motion& pose_source,
                               double seconds, const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero(),
                               double dt = 0.002) {
  Reference r;
  r.dt_s = dt;
  r.num_frames = static_cast<int>(seconds / dt) + 1;
  r.qpos.resize(m->nq, r.num_frames);
  r.qvel = Eigen::MatrixXd::Zero(m->nv, r.num_frames);
  r.qacc = Eigen::MatrixXd::Zero(m->nv, r.num_frames);
  std::vector<double> q(static_cast<size_t>(m->nq));
  PoseToQpos(h, m, pose_source.clip.frame(0), pose_source.X_WS(), q.data());
  for (int t = 0; t < r.num_frames; ++t) {
    for (int i = 0; i < m->nq; ++i) r.qpos(i, t) = q[static_cast<size_t>(i)];
    r.qpos.block<3, 1>(0, t) += velocity * (t * dt);  // free joint position
    r.qvel.block<3, 1>(0, t) = velocity;
  }
  r.speed_mps = velocity.norm();
  r.frequency_hz = 1.0;
  return r;
}

}  // namespace gaitspace::physics::testing
