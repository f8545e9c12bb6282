#include "gaitspace/physics/judged_motion.h"

#include <algorithm>
#include <cmath>

#include "gaitspace/physics/reference.h"

namespace gaitspace::physics {

Expected<JudgedMotion> SampleJudgedGait(const Humanoid& humanoid, const mjModel* m, const gait::PostureSeries& series,
                                        const gait::PostureSpace& space, const gait::GaitSamplingOptions& sampling,
                                        const std::optional<ContactCleanupOptions>& cleanup) {
  Expected<motion::Motion> raw = gait::SampleGait(series, space, sampling);
  if (!raw) return std::move(raw).take_error();
  JudgedMotion out;
  out.motion = std::move(raw).value();
  if (!cleanup) return out;
  ReferenceOptions ro;
  ro.cycles = sampling.cycles;
  Expected<Reference> reference = ReferenceFromGait(humanoid, m, series, space, ro);
  if (!reference) return std::move(reference).take_error();
  Expected<Reference> cleaned = CleanFootContacts(humanoid, m, *reference, *cleanup);
  if (!cleaned) {
    out.why = "feet not cleaned: " + cleaned.error();
    return out;
  }
  motion::Clip& clip = out.motion.clip;
  const Eigen::Isometry3d X_WS = out.motion.X_WS();
  for (int f = 0; f < clip.num_frames; ++f) {
    const long k = std::clamp<long>(std::lround(f * clip.frame_time / cleaned->dt_s), 0, cleaned->num_frames - 1);
    if (!QposToPose(humanoid, m, cleaned->qpos.col(k).data(), X_WS, clip.frame(f))) {
      return Error{"the cleaned pose cannot be written in the root's channels"};
    }
  }
  out.cleaned = true;
  return out;
}

}  // namespace gaitspace::physics
