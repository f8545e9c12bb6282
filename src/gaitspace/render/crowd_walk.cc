#include "gaitspace/render/crowd_walk.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

namespace gaitspace::render {

namespace {

// Blend colours: distinct, mid-bright, none of them the floor's grey.
constexpr float kPalette[][3] = {{0.85f, 0.33f, 0.25f}, {0.25f, 0.55f, 0.85f}, {0.35f, 0.75f, 0.35f},
                                 {0.90f, 0.70f, 0.20f}, {0.60f, 0.40f, 0.80f}, {0.20f, 0.75f, 0.75f},
                                 {0.85f, 0.45f, 0.65f}, {0.55f, 0.55f, 0.20f}};
constexpr int kPaletteSize = static_cast<int>(sizeof kPalette / sizeof kPalette[0]);

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

bool CrowdWalkOptions::IsValid(std::string* error) const {
  if (characters < 1 || characters > kMaxCharacters) {
    *error = "crowd: characters must be in [1, " + std::to_string(kMaxCharacters) + "], not " + std::to_string(characters);
  } else if (!(spacing_m > 0 && std::isfinite(spacing_m))) {
    *error = "crowd: spacing must be > 0 m";
  } else if (!(bone_radius_m > 0 && std::isfinite(bone_radius_m)) || !std::isfinite(floor_z_m) ||
             !(beside_m >= 0 && std::isfinite(beside_m))) {
    *error = "crowd: bone radius must be > 0 m, the floor height finite and the side gap >= 0 m";
  } else {
    return true;
  }
  return false;
}

Expected<CrowdWalk> CrowdWalk::Create(const gait::GaitSet& set, const std::vector<std::vector<double>>& blends,
                                      const CrowdWalkOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  if (blends.empty()) return Error{"crowd: no blends to walk"};
  Expected<gait::CrowdPoseEvaluator> crowd = gait::CrowdPoseEvaluator::Create(set, options.characters);
  if (!crowd) return std::move(crowd).take_error();
  Expected<gait::CrowdJoints> joints = gait::CrowdJoints::Create(*set.space, *crowd);
  if (!joints) return std::move(joints).take_error();
  CrowdWalk w(std::move(crowd).value(), std::move(joints).value());
  w.options_ = options;
  w.num_blends_ = static_cast<int>(blends.size());
  std::vector<int> shared;
  for (size_t b = 0; b < blends.size(); ++b) {
    Expected<int> t = w.crowd_.AddSharedWeights(blends[b]);
    if (!t) return Error{"crowd: blend " + std::to_string(b) + ": " + t.error()};
    shared.push_back(*t);
  }
  const int n = options.characters;
  // Rows across, files along the walk: a block about twice as deep as wide.
  const int rows = std::max(1, static_cast<int>(std::lround(std::sqrt(n / 2.0))));
  const int files = (n + rows - 1) / rows;
  const double file_m = 1.5 * options.spacing_m;
  w.width_m_ = rows * options.spacing_m;
  w.depth_m_ = files * file_m;
  const double y0 = options.beside_m > 0 ? -(options.beside_m + 0.5 * w.width_m_) : 0.0;
  std::mt19937 engine(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int c = 0; c < n; ++c) {
    const int b = static_cast<int>((static_cast<unsigned>(c) + options.seed) % blends.size());
    if (Status st = w.crowd_.UseShared(c, shared[static_cast<size_t>(b)]); !st) return Error{st.error()};
    w.blend_of_.push_back(b);
    w.start_phase_.push_back(unit(engine));
    const int row = c % rows, file = c / rows;
    // A little jitter so that the block does not look drilled.
    w.start_xy_.emplace_back((file - 0.5 * (files - 1)) * file_m + 0.3 * file_m * (unit(engine) - 0.5),
                             y0 + (row - 0.5 * (rows - 1)) * options.spacing_m +
                                 0.2 * options.spacing_m * (unit(engine) - 0.5));
  }
  for (int c = 0; c < n; ++c) w.mean_speed_mps_ += w.crowd_.speed_mps(c) / n;
  w.phases_.resize(static_cast<size_t>(n));
  w.rotations_.resize(static_cast<size_t>(n) * w.crowd_.num_rotations() * 4);
  w.roots_.resize(static_cast<size_t>(n) * 3);
  w.angles_.resize(static_cast<size_t>(n) * w.crowd_.num_angles());
  w.positions_.resize(static_cast<size_t>(n) * w.joints_.num_joints() * 3);
  // Hip height: the first character's body root at t = 0.
  std::vector<BoneInstance> unused;
  if (Status st = w.Bones(0.0, &unused); !st) return Error{st.error()};
  w.hip_height_m_ = w.roots_[2];
  return w;
}

Eigen::Vector3d CrowdWalk::Centre(double t_s) const {
  const double y = options_.beside_m > 0 ? -(options_.beside_m + 0.5 * width_m_) : 0.0;
  return Eigen::Vector3d(mean_speed_mps_ * t_s, y, options_.floor_z_m + hip_height_m_);
}

Status CrowdWalk::Bones(double t_s, std::vector<BoneInstance>* bones) {
  const Clock::time_point t0 = Clock::now();
  const int n = num_characters();
  for (int c = 0; c < n; ++c) {
    phases_[static_cast<size_t>(c)] = start_phase_[static_cast<size_t>(c)] + crowd_.frequency_hz(c) * t_s;
  }
  if (Status st = crowd_.Evaluate(phases_, {rotations_, roots_, angles_}); !st) return st;
  evaluate_ms_ = MsSince(t0);
  const Clock::time_point t1 = Clock::now();
  if (Status st = joints_.Positions(rotations_, roots_, angles_, n, positions_); !st) return st;
  const int joints = joints_.num_joints();
  const double centre_x = mean_speed_mps_ * t_s;
  bones->clear();
  bones->reserve(static_cast<size_t>(n) * static_cast<size_t>(joints - 1));
  for (int c = 0; c < n; ++c) {
    const float* p = positions_.data() + static_cast<size_t>(c) * joints * 3;
    // The forward travel is in p's x; keep the character within half the depth of the middle.
    const double x0 = start_xy_[static_cast<size_t>(c)].x() + p[0];
    const double wrapped = x0 - depth_m_ * std::floor((x0 - centre_x) / depth_m_ + 0.5);
    const float dx = static_cast<float>(wrapped - p[0]);
    const float dy = static_cast<float>(start_xy_[static_cast<size_t>(c)].y());
    const float dz = static_cast<float>(options_.floor_z_m);
    const float* colour = kPalette[blend_of_[static_cast<size_t>(c)] % kPaletteSize];
    for (int k = 1; k < joints; ++k) {
      const float* a = p + 3 * joints_.parents()[static_cast<size_t>(k)];
      const float* b = p + 3 * k;
      if (!std::isfinite(a[0] + a[1] + a[2] + b[0] + b[1] + b[2])) {
        bones->clear();
        return Error{"crowd: character " + std::to_string(c) + "'s pose is not finite (a blend too far outside the set?)"};
      }
      BoneInstance bone;
      bone.a[0] = a[0] + dx, bone.a[1] = a[1] + dy, bone.a[2] = a[2] + dz;
      bone.b[0] = b[0] + dx, bone.b[1] = b[1] + dy, bone.b[2] = b[2] + dz;
      bone.radius = static_cast<float>(options_.bone_radius_m);
      for (int i = 0; i < 3; ++i) bone.rgba[i] = colour[i];
      bones->push_back(bone);
    }
  }
  bones_ms_ = MsSince(t1);
  return Status::Ok();
}

}  // namespace gaitspace::render
