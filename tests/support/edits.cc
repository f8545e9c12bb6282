#include "edits.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <vector>

#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/euler.h"

namespace gaitspace::testing {

namespace {

// The clip columns of the body root's X, Y and Z position channels (source axes).
std::array<int, 3> RootPositionColumns(const motion::Motion& m) {
  const int root = motion::MeasureBody({m.skeleton, m.clip}, m.X_WS()).body_root;
  assert(root >= 0);
  const motion::Joint& j = m.skeleton.joint(root);
  std::array<int, 3> cols = {-1, -1, -1};
  for (size_t k = 0; k < j.channels.size(); ++k) {
    if (!motion::IsRotation(j.channels[k])) cols[static_cast<size_t>(motion::ChannelAxis(j.channels[k]))] = j.first_channel + static_cast<int>(k);
  }
  assert(cols[0] >= 0 && cols[1] >= 0 && cols[2] >= 0);
  return cols;
}

// The clip columns of the rotation channels of each leg: the joints from a foot leaf up to, not
// including, the pelvis.
std::array<std::vector<int>, 2> LegRotationColumns(const motion::Motion& m) {
  const motion::BodyMeasures b = motion::MeasureBody({m.skeleton, m.clip}, m.X_WS());
  assert(b.pelvis >= 0 && b.feet.size() == 2);
  std::array<std::vector<int>, 2> cols;
  for (size_t k = 0; k < 2; ++k) {
    for (int j = b.feet[k]; j >= 0 && j != b.pelvis; j = m.skeleton.joint(j).parent) {
      const motion::Joint& joint = m.skeleton.joint(j);
      for (size_t c = 0; c < joint.channels.size(); ++c) {
        if (motion::IsRotation(joint.channels[c])) cols[k].push_back(joint.first_channel + static_cast<int>(c));
      }
    }
  }
  return cols;
}

}  // namespace

motion::Motion LegShifted(const motion::Motion& m, int frames) {
  motion::Motion out = m;
  const int n = m.clip.num_frames;
  const std::array<std::vector<int>, 2> legs = LegRotationColumns(m);
  for (int col : legs[1]) {
    for (int f = 0; f < n; ++f) {
      const int from = f + frames < n ? f + frames : std::max(0, f - frames);
      out.clip.values[static_cast<size_t>(f) * m.clip.num_channels + col] = m.clip.at(from, col);
    }
  }
  return out;
}

motion::Motion LegsFrozen(const motion::Motion& m) {
  motion::Motion out = m;
  const std::array<std::vector<int>, 2> legs = LegRotationColumns(m);
  for (const std::vector<int>& leg : legs) {
    for (int col : leg) {
      for (int f = 0; f < m.clip.num_frames; ++f) out.clip.values[static_cast<size_t>(f) * m.clip.num_channels + col] = m.clip.at(0, col);
    }
  }
  return out;
}

motion::Motion TimeScaled(const motion::Motion& m, double factor) {
  motion::Motion out = m;
  out.clip.frame_time = m.clip.frame_time / factor;
  return out;
}

motion::Motion RootRaised(const motion::Motion& m, double dz_m) {
  motion::Motion out = m;
  const std::array<int, 3> cols = RootPositionColumns(m);
  const Eigen::Vector3d up_S = m.X_WS().linear().transpose() * Eigen::Vector3d::UnitZ();
  for (int f = 0; f < m.clip.num_frames; ++f) {
    double* v = out.clip.values.data() + static_cast<std::ptrdiff_t>(f) * m.clip.num_channels;
    for (int a = 0; a < 3; ++a) v[cols[static_cast<size_t>(a)]] += dz_m * up_S[a];
  }
  return out;
}

motion::Motion RootTravelScaled(const motion::Motion& m, double factor) {
  motion::Motion out = m;
  const std::array<int, 3> cols = RootPositionColumns(m);
  const Eigen::Matrix3d R_WS = m.X_WS().linear();
  auto at = [&](int f) {
    const double* v = m.clip.values.data() + static_cast<std::ptrdiff_t>(f) * m.clip.num_channels;
    return Eigen::Vector3d(v[cols[0]], v[cols[1]], v[cols[2]]);
  };
  const Eigen::Vector3d p0_W = R_WS * at(0);
  for (int f = 0; f < m.clip.num_frames; ++f) {
    Eigen::Vector3d p_W = R_WS * at(f);
    p_W.head<2>() = p0_W.head<2>() + factor * (p_W.head<2>() - p0_W.head<2>());
    const Eigen::Vector3d p_S = R_WS.transpose() * p_W;
    double* v = out.clip.values.data() + static_cast<std::ptrdiff_t>(f) * m.clip.num_channels;
    for (int a = 0; a < 3; ++a) v[cols[static_cast<size_t>(a)]] = p_S[a];
  }
  return out;
}

motion::Motion InPlace(const motion::Motion& m) { return RootTravelScaled(m, 0.0); }

motion::Motion AuthoredLoop(const motion::Motion& m, int first, int count, int blend) {
  assert(first >= blend && blend < count && first + count < m.clip.num_frames);
  const int c = m.clip.num_channels;
  const std::array<int, 3> pos = RootPositionColumns(m);
  motion::Motion out = m;
  out.clip.num_frames = count;
  out.clip.values.assign(m.clip.values.begin() + static_cast<std::ptrdiff_t>(first) * c,
                         m.clip.values.begin() + static_cast<std::ptrdiff_t>(first + count) * c);
  for (int f = count - blend; f < count; ++f) {
    // Smoothstep: 1 with zero slope at the last frame, so the seam is smooth in velocity too.
    const double x = static_cast<double>(f - (count - blend) + 1) / blend;
    const double w = x * x * (3.0 - 2.0 * x);
    for (int k = 0; k < c; ++k) {
      const double here = m.clip.at(first + f, k);
      double there = m.clip.at(first + f - count, k);  // one stride earlier
      if (k == pos[0] || k == pos[1] || k == pos[2]) {
        there += m.clip.at(first + count, k) - m.clip.at(first, k);  // carried on by a stride
      } else {
        there = here + motion::WrapNear(there - here, 0.0);
      }
      out.clip.values[static_cast<size_t>(f * c + k)] = (1.0 - w) * here + w * there;
    }
  }
  return out;
}

}  // namespace gaitspace::testing
