// Clip: the MOTION section of a BVH file: one row of channel values per frame.
#pragma once

#include <span>
#include <vector>

namespace gaitspace::motion {

struct Clip {
  double frame_time = 0.0;  // seconds between frames, > 0
  int num_frames = 0;
  int num_channels = 0;
  std::vector<double> values;  // (num_frames x num_channels), row-major

  std::span<const double> frame(int f) const {
    return {values.data() + static_cast<std::ptrdiff_t>(f) * num_channels,
            static_cast<size_t>(num_channels)};
  }
  std::span<double> frame(int f) {
    return {values.data() + static_cast<std::ptrdiff_t>(f) * num_channels,
            static_cast<size_t>(num_channels)};
  }
  double& at(int f, int c) { return values[static_cast<size_t>(f) * static_cast<size_t>(num_channels) + static_cast<size_t>(c)]; }
  double at(int f, int c) const { return values[static_cast<size_t>(f) * static_cast<size_t>(num_channels) + static_cast<size_t>(c)]; }
  double fps() const { return 1.0 / frame_time; }
  // Time spanned by the frames: (num_frames - 1) * frame_time.
  double duration() const { return num_frames > 1 ? (num_frames - 1) * frame_time : 0.0; }
};

}  // namespace gaitspace::motion
