#include "gaitspace/gait/gait_sampling.h"

#include <cmath>

namespace gaitspace::gait {

bool GaitSamplingOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(fps > 0.0 && fps <= 1000.0)) return fail("fps must be in (0, 1000]");
  if (cycles < 1 || cycles > 10000) return fail("cycles must be in [1, 10000]");
  if (!std::isfinite(start_phase)) return fail("start_phase must be finite");
  return true;
}

Expected<motion::Motion> SampleGait(const PostureSeries& series, const PostureSpace& space,
                                    const GaitSamplingOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  if (!(series.frequency_hz > 0.0) || !std::isfinite(series.speed_mps)) {
    return Error{"gait has no valid stride frequency or speed"};
  }
  const double frames_real = options.cycles * series.period_s() * options.fps;
  if (frames_real > 1e7) return Error{"more than 10^7 frames requested"};
  const int frames = std::max(1, static_cast<int>(std::lround(frames_real)));
  motion::Motion m;
  m.skeleton = space.skeleton();
  m.source = space.source();
  m.clip.frame_time = 1.0 / options.fps;
  m.clip.num_frames = frames;
  m.clip.num_channels = m.skeleton.num_channels();
  m.clip.values.resize(static_cast<size_t>(frames) * static_cast<size_t>(m.clip.num_channels));
  Eigen::VectorXd p(series.dimension());
  for (int f = 0; f < frames; ++f) {
    const double t = f / options.fps;
    series.Evaluate(options.start_phase + t * series.frequency_hz, p);
    if (!p.allFinite()) return Error{"gait posture is not finite at frame " + std::to_string(f)};
    const std::span<const double> previous = f > 0 ? std::span<const double>(m.clip.frame(f - 1)) : std::span<const double>();
    space.ToChannels(p, series.speed_mps * t, previous, m.clip.frame(f));
  }
  return m;
}

}  // namespace gaitspace::gait
