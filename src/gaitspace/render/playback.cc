#include "gaitspace/render/playback.h"

#include <algorithm>
#include <cmath>

namespace gaitspace::render {

void ShowReference(const mjModel* m, const physics::Reference& reference, double t, double offset_y_m, mjData* d) {
  const double duration = reference.duration_s();
  if (duration > 0) t = std::fmod(std::max(t, 0.0), duration);
  const int frame = std::clamp(static_cast<int>(std::lround(t / reference.dt_s)), 0, reference.num_frames - 1);
  mju_copy(d->qpos, reference.qpos.col(frame).data(), m->nq);
  mju_copy(d->qvel, reference.qvel.col(frame).data(), m->nv);
  mju_copy(d->qacc, reference.qacc.col(frame).data(), m->nv);
  d->qpos[1] += offset_y_m;  // the free root's world y
  mj_kinematics(m, d);
  mj_comPos(m, d);
}

const SimFrame* FrameAt(const std::vector<SimFrame>& frames, double t) {
  if (frames.empty()) return nullptr;
  auto after = std::upper_bound(frames.begin(), frames.end(), t,
                                [](double time, const SimFrame& f) { return time < f.time_s; });
  return after == frames.begin() ? &frames.front() : &*(after - 1);
}

void ShowSimFrame(const mjModel* m, const SimFrame& frame, double offset_y_m, mjData* d) {
  if (offset_y_m == 0) {
    ApplySimFrame(m, frame, d);
    return;
  }
  SimFrame moved = frame;
  moved.qpos[1] += offset_y_m;
  ApplySimFrame(m, moved, d);
}

}  // namespace gaitspace::render
