#include "walks.h"

#include <cmath>

#include <gtest/gtest.h>

namespace gaitspace::testing {

motion::Motion Walk(const motion::WalkStyle& style, int cycles, double fps, double stature_m) {
  motion::WalkOptions o;
  o.style = style;
  o.cycles = cycles;
  o.fps = fps;
  o.body.stature_m = stature_m;
  Expected<motion::Motion> m = motion::SynthesizeWalk(o);
  EXPECT_TRUE(m.ok()) << m.error();
  return m.ok() ? std::move(m).value() : motion::Motion{};
}

double PhaseDistance(double a, double b) { return std::abs(std::remainder(a - b, 1.0)); }

std::vector<std::pair<std::string, motion::WalkStyle>> WalkStyles() {
  std::vector<std::pair<std::string, motion::WalkStyle>> out;
  for (const std::string& name : motion::WalkStyleNames()) {
    Expected<motion::WalkStyle> s = motion::WalkStyleByName(name);
    EXPECT_TRUE(s.ok()) << name;
    if (s) out.emplace_back(name, *s);
  }
  return out;
}

motion::Motion Frames(const motion::Motion& m, int first, int count) {
  EXPECT_TRUE(first >= 0 && count >= 0 && first + count <= m.clip.num_frames) << first << "+" << count;
  motion::Motion out = m;
  out.clip.num_frames = count;
  const auto begin = m.clip.values.begin() + static_cast<std::ptrdiff_t>(first) * m.clip.num_channels;
  out.clip.values.assign(begin, begin + static_cast<std::ptrdiff_t>(count) * m.clip.num_channels);
  return out;
}

motion::Motion StandAround(const motion::Motion& walk, int before, int after) {
  motion::Motion m = walk;
  const std::span<const double> first = walk.clip.frame(0);
  const std::span<const double> last = walk.clip.frame(walk.clip.num_frames - 1);
  m.clip.values.clear();
  for (int i = 0; i < before; ++i) m.clip.values.insert(m.clip.values.end(), first.begin(), first.end());
  m.clip.values.insert(m.clip.values.end(), walk.clip.values.begin(), walk.clip.values.end());
  for (int i = 0; i < after; ++i) m.clip.values.insert(m.clip.values.end(), last.begin(), last.end());
  m.clip.num_frames = walk.clip.num_frames + before + after;
  return m;
}

}  // namespace gaitspace::testing
