#include "gaitspace/gait/gait_fit.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "gaitspace/gait/pca.h"
#include "gaitspace/gait/phase_alignment.h"
#include "gaitspace/gait/stride_period.h"
#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::gait {

bool GaitFitOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (num_components < 1 || num_components > 64) return fail("--pcs must be in [1, 64]");
  if (harmonics == 0 && num_components > 4) return fail("the paper form has at most 4 components: give --harmonics");
  if (harmonics < 0 || harmonics > 16) return fail("--harmonics must be in [0, 16]");
  return segment.IsValid(error);
}

std::string GaitFitSummary::BriefReport() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "frames %d-%d (%d strides), period %.3f s, speed %.3f m/s, variance %.1f%%, R2 %.3f, "
                "rms %.2f deg / %.1f mm, compression %.0fx",
                first_frame, first_frame + num_frames - 1, num_cycles, period_s, speed_mps, 100 * variance_explained,
                fit_r2, rms_angle_error_deg, 1000 * rms_position_error_m, compression_ratio);
  return buf;
}

namespace {

// Angle (rad) between the rotations that two postures give one block.
double BlockAngle(const PostureSpace& space, const PostureBlock& b, const Eigen::VectorXd& p, const Eigen::VectorXd& q) {
  if (b.kind == PostureBlock::Kind::kChannelAngle) return std::abs(p[b.column] - q[b.column]);
  const Eigen::Matrix3d Ra = RotationExp(p.segment<3>(b.column));
  const Eigen::Matrix3d Rb = RotationExp(q.segment<3>(b.column));
  (void)space;
  return Eigen::AngleAxisd(Ra.transpose() * Rb).angle();
}

}  // namespace

Expected<GaitModel> FitGait(const motion::Motion& motion, const GaitFitOptions& options, GaitFitSummary* summary) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  const motion::BodyMeasures body = motion::MeasureBody({motion.skeleton, motion.clip}, motion.X_WS());
  if (body.body_root < 0) return Error{"no body root found"};
  Expected<StridePeriod> period = EstimateStridePeriod(motion);
  if (!period) return Error{"stride period: " + period.error()};
  Expected<WalkSegment> seg = FindWalkSegment(motion, body.body_root, period->period_s, options.segment);
  if (!seg) return std::move(seg).take_error();

  std::shared_ptr<const PostureSpace> space = options.space;
  if (space) {
    if (!space->skeleton().SameAs(motion.skeleton, 1e-6, &why)) return Error{"skeleton differs from the set's: " + why};
  } else {
    Expected<PostureSpace> created =
        PostureSpace::Create(motion, body.body_root, seg->frame, seg->first_frame, seg->num_frames);
    if (!created) return std::move(created).take_error();
    space = std::make_shared<const PostureSpace>(std::move(created).value());
  }
  const double dt = motion.clip.frame_time;
  const Eigen::MatrixXd P = space->FromFrames(motion, seg->first_frame, seg->num_frames, seg->frame, seg->speed_mps);
  if (!P.allFinite()) return Error{"non-finite posture in the clip"};
  Expected<Pca> pca = ComputePca(P, options.num_components);
  if (!pca) return std::move(pca).take_error();
  const Eigen::MatrixXd C = (P.rowwise() - pca->mean.transpose()) * pca->basis;  // (n x K)

  FourierFitOptions fo;
  fo.harmonics = options.harmonics == 0 ? PaperHarmonics(options.num_components)
                                        : AllHarmonics(options.num_components, options.harmonics);
  fo.initial_period_s = std::clamp(period->period_s, fo.min_period_s, fo.max_period_s);
  FourierFitSummary fs;
  Expected<FourierFit> fit = FitFourier(C, dt, fo, &fs);
  if (!fit) return Error{"Fourier fit: " + fit.error()};

  GaitModel model;
  model.name = options.name;
  model.space = space;
  model.frequency_hz = fit->omega / (2.0 * std::numbers::pi);
  model.speed_mps = seg->speed_mps;
  model.mean = pca->mean;
  for (int k = 0; k < options.num_components; ++k) {
    const FourierComponent& fc = fit->components[static_cast<size_t>(k)];
    model.components.push_back({pca->basis.col(k), fc.harmonics, fc.amplitude, fc.phase});
  }
  // Phase alignment: move phase 0 to the left heel strike.
  Expected<HeelStrikes> strikes = FindHeelStrikes(model.Series(), *space);
  if (!strikes) return std::move(strikes).take_error();
  const double shift = strikes->left_phase;
  for (GaitComponent& c : model.components) {
    for (size_t i = 0; i < c.harmonics.size(); ++i) {
      c.phase[i] = motion::WrapNear(c.phase[i] + 2.0 * std::numbers::pi * c.harmonics[i] * shift, 0.0);
    }
  }

  if (summary) {
    GaitFitSummary& s = *summary;
    s.first_frame = seg->first_frame;
    s.num_frames = seg->num_frames;
    s.num_cycles = seg->num_cycles;
    s.frequency_hz = model.frequency_hz;
    s.period_s = 1.0 / model.frequency_hz;
    s.speed_mps = model.speed_mps;
    s.variance_explained = pca->variance_explained();
    s.fit_r2 = fs.r2;
    s.fourier = fs;
    s.left_heel_strike_phase = shift;
    // Reconstruction errors over the segment: model at the data's times (phase = f t - shift).
    const PostureSeries series = model.Series();
    double angle_sq = 0, pos_sq = 0;
    long angle_n = 0, pos_n = 0;
    std::vector<double> channels(static_cast<size_t>(motion.skeleton.num_channels()));
    Eigen::Matrix3Xd p_data, p_model;
    std::vector<bool> in_body(static_cast<size_t>(motion.skeleton.num_joints()), false);
    for (int i = 0; i < motion.skeleton.num_joints(); ++i) {
      const int parent = motion.skeleton.joint(i).parent;
      in_body[static_cast<size_t>(i)] = i == space->body_root() || (parent >= 0 && in_body[static_cast<size_t>(parent)]);
    }
    for (int i = 0; i < seg->num_frames; ++i) {
      const double t = i * dt;
      const Eigen::VectorXd q = series.Evaluate(t * model.frequency_hz - shift);
      const Eigen::VectorXd p = P.row(i).transpose();
      for (const PostureBlock& b : space->blocks()) {
        if (b.kind == PostureBlock::Kind::kRootPosition) continue;
        const double a = BlockAngle(*space, b, p, q);
        angle_sq += a * a;
        ++angle_n;
      }
      space->ToChannels(q, model.speed_mps * t, {}, channels);
      motion::ComputeWorldPositions(motion.skeleton, channels, motion.X_WS(), &p_model);
      motion::ComputeWorldPositions(motion.skeleton, motion.clip.frame(seg->first_frame + i),
                                    seg->frame.X_CW() * motion.X_WS(), &p_data);
      for (int j = 0; j < motion.skeleton.num_joints(); ++j) {
        if (!in_body[static_cast<size_t>(j)]) continue;
        pos_sq += (p_model.col(j) - p_data.col(j)).squaredNorm();
        ++pos_n;
      }
    }
    s.rms_angle_error_deg = std::sqrt(angle_sq / std::max(1L, angle_n)) * 180.0 / std::numbers::pi;
    s.rms_position_error_m = std::sqrt(pos_sq / std::max(1L, pos_n));
    int sines = 0;
    for (const GaitComponent& c : model.components) sines += static_cast<int>(c.harmonics.size());
    const double model_numbers = static_cast<double>((options.num_components + 1) * space->dimension() + 2 * sines + 2);
    s.compression_ratio = static_cast<double>(seg->num_frames) * motion.skeleton.num_channels() / model_numbers;
  }
  return model;
}

}  // namespace gaitspace::gait
