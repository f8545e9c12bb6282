#include "gaitspace/gait/gait_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/QR>

#include "gaitspace/gait/foot_contact.h"
#include "gaitspace/gait/pca.h"
#include "gaitspace/gait/phase_alignment.h"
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
  return cycles.IsValid(error);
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
double BlockAngle(const PostureBlock& b, const Eigen::VectorXd& p, const Eigen::VectorXd& q) {
  if (b.kind == PostureBlock::Kind::kChannelAngle) return std::abs(p[b.column] - q[b.column]);
  const Eigen::Matrix3d Ra = RotationExp(p.segment<3>(b.column));
  const Eigen::Matrix3d Rb = RotationExp(q.segment<3>(b.column));
  return Eigen::AngleAxisd(Ra.transpose() * Rb).angle();
}

// One clip's share of a fit: its steady segment and posture matrix in the fit's space.
struct ClipData {
  const motion::Motion* motion = nullptr;  // the clip, or `owned`
  std::shared_ptr<const motion::Motion> owned;  // the clip carried (gait_cycles.h)
  WalkSegment segment;
  double period_s = 0;    // from the gait events (exact for a loop)
  std::vector<int> feet;  // the two foot leaves (body_measures.h)
  Eigen::MatrixXd P;      // (num_frames x m) postures of the segment
  // (num_frames) each frame's gait phase from the left heel strikes (StridePhase), or empty.
  std::vector<double> stride_phase;
  double stride_frequency_hz = 0;  // strides per second between the first and last of them
  // (2 x num_frames) the slow drift of the root taken out of P's forward and lateral position
  // (RemoveRootTrend), metres: the model is the steady gait about it.
  Eigen::Matrix2Xd root_trend;
};

// The gait phase of each frame of a segment, in strides, 0 at a left heel strike: linear between
// consecutive left heel strikes, so that every stride spans one unit however long it took (time
// normalised to the gait cycle, as gait analysis plots it), and beyond the first and last strike
// at the rate of the stride next to it. A fit at one frequency instead lets an irregular take
// drift out of phase: a walk that speeds up from 2.2 to 1.8 s strides ends a third of a stride
// off (Bandai dataset-1 "sad": R2 0.49 at one frequency). Empty (no phase) with fewer than two
// strikes in the segment, or where two of them are not one stride apart (outside 0.5-1.5 of the
// segment's period: a strike missed or doubled).
std::vector<double> StridePhase(const std::vector<double>& strikes, const WalkSegment& seg, double frame_time,
                                double* frequency_hz) {
  const double first = seg.first_frame, last = seg.first_frame + seg.num_frames - 1;
  const double period = seg.period_s / frame_time;  // frames
  std::vector<double> anchors;
  for (double f : strikes) {
    if (f >= first - 0.5 && f <= last + 0.5) anchors.push_back(f);
  }
  if (anchors.size() < 2) return {};
  for (size_t k = 1; k < anchors.size(); ++k) {
    const double d = anchors[k] - anchors[k - 1];
    if (d < 0.5 * period || d > 1.5 * period) return {};
  }
  *frequency_hz = static_cast<double>(anchors.size() - 1) / ((anchors.back() - anchors.front()) * frame_time);
  std::vector<double> phase(static_cast<size_t>(seg.num_frames));
  size_t k = 0;  // the stride [anchors[k], anchors[k + 1]] that holds (or is nearest to) the frame
  for (int i = 0; i < seg.num_frames; ++i) {
    const double f = first + i;
    while (k + 2 < anchors.size() && f > anchors[k + 1]) ++k;
    phase[static_cast<size_t>(i)] = static_cast<double>(k) + (f - anchors[k]) / (anchors[k + 1] - anchors[k]);
  }
  return phase;
}

// The phase f t - shift of each of n frames (t from the first): one frequency throughout.
std::vector<double> UniformPhase(long n, double frame_time, double frequency_hz, double shift) {
  std::vector<double> phase(static_cast<size_t>(n));
  for (long r = 0; r < n; ++r) phase[static_cast<size_t>(r)] = frequency_hz * r * frame_time - shift;
  return phase;
}

// A take whose walker speeds up or drifts sideways has a root that, relative to v t, follows a
// slow trend besides its stride-periodic sway; sines fitted to that trend turn it into a surge
// within every stride that the model's contacts must then push (Bandai dataset-1 "tired",
// 0.97 -> 1.17 m/s over 7 strides: residual 0.15 bw). Removes from the root's forward and
// lateral position the linear and quadratic part of a joint fit with harmonics 1..kTrendHarmonics
// of the gait phase (so the sway is not taken for trend), keeping the mean. phase: (rows of P).
constexpr int kTrendHarmonics = 6;
// Returns the trend removed, (2 x rows of P): forward, lateral, in metres (zero where none was).
Eigen::Matrix2Xd RemoveRootTrend(const PostureSpace& space, const std::vector<double>& phase, Eigen::MatrixXd* P) {
  const long n = P->rows();
  Eigen::Matrix2Xd trend = Eigen::Matrix2Xd::Zero(2, n);
  if (n < 4 * kTrendHarmonics + 3 || static_cast<long>(phase.size()) != n) return trend;
  int column = -1;
  for (const PostureBlock& b : space.blocks()) {
    if (b.kind == PostureBlock::Kind::kRootPosition) column = b.column;
  }
  if (column < 0) return trend;
  const double mid = 0.5 * (phase.front() + phase.back()), half = std::max(1e-9, 0.5 * (phase.back() - phase.front()));
  Eigen::MatrixXd A(n, 3 + 2 * kTrendHarmonics);
  for (long r = 0; r < n; ++r) {
    const double u = phase[static_cast<size_t>(r)];
    const double x = (u - mid) / half;  // in [-1, 1]: a well-conditioned polynomial
    A(r, 0) = 1.0;
    A(r, 1) = x;
    A(r, 2) = x * x;
    for (int h = 1; h <= kTrendHarmonics; ++h) {
      A(r, 1 + 2 * h) = std::sin(2.0 * std::numbers::pi * h * u);
      A(r, 2 + 2 * h) = std::cos(2.0 * std::numbers::pi * h * u);
    }
  }
  const auto qr = A.colPivHouseholderQr();
  for (int axis : {1, 2}) {  // forward, lateral (0 is the height)
    const Eigen::VectorXd c = qr.solve(P->col(column + axis));
    if (!c.allFinite()) continue;
    trend.row(axis - 1) = (c[1] * A.col(1) + c[2] * A.col(2)).transpose();
    P->col(column + axis) -= trend.row(axis - 1).transpose();
  }
  return trend;
}

Expected<ClipData> PrepareClip(const motion::Motion& clip, const GaitFitOptions& options,
                               std::shared_ptr<const PostureSpace>* space) {
  std::string why;
  const motion::BodyMeasures body = motion::MeasureBody({clip.skeleton, clip.clip}, clip.X_WS());
  if (body.body_root < 0) return Error{"no body root found"};
  Expected<GaitCycles> cycles = FindGaitCycles(clip, options.cycles);
  if (!cycles) return std::move(cycles).take_error();
  ClipData c;
  // A curved walk is fitted straightened, an in-place one given its travel: on that copy, which
  // the clip data then owns.
  if (cycles->carried) c.owned = std::make_shared<const motion::Motion>(std::move(*cycles->carried));
  const motion::Motion& motion = c.owned ? *c.owned : clip;
  const WalkSegment* seg = &cycles->segment;
  if (*space) {
    if (!(*space)->skeleton().SameAs(motion.skeleton, 1e-6, &why)) return Error{"skeleton differs from the set's: " + why};
  } else {
    Expected<PostureSpace> created =
        PostureSpace::Create(motion, body.body_root, seg->frame, seg->first_frame, seg->num_frames);
    if (!created) return std::move(created).take_error();
    *space = std::make_shared<const PostureSpace>(std::move(created).value());
  }
  c.motion = &motion;
  c.segment = *seg;
  c.period_s = seg->period_s;
  c.feet = body.feet;
  c.P = (*space)->FromFrames(motion, seg->first_frame, seg->num_frames, seg->frame, seg->speed_mps);
  if (!c.P.allFinite()) return Error{"non-finite posture in the clip"};
  if (!seg->loop) c.stride_phase = StridePhase(cycles->left_strikes, *seg, motion.clip.frame_time, &c.stride_frequency_hz);
  c.root_trend = RemoveRootTrend(**space, c.stride_phase, &c.P);
  return c;
}

// Moves phase 0 of the model to its left heel strike; returns the strikes found before the
// shift, left_phase being the shift (stride fractions): the model before alignment at phase u
// equals the aligned model at u - shift.
Expected<HeelStrikes> AlignToLeftHeelStrike(GaitModel* model) {
  Expected<HeelStrikes> strikes = FindHeelStrikes(model->Series(), *model->space);
  if (!strikes) return std::move(strikes).take_error();
  const double shift = strikes->left_phase;
  for (GaitComponent& c : model->components) {
    for (size_t i = 0; i < c.harmonics.size(); ++i) {
      c.phase[i] = motion::WrapNear(c.phase[i] + 2.0 * std::numbers::pi * c.harmonics[i] * shift, 0.0);
    }
  }
  return strikes;
}

// Squared reconstruction errors of one clip: the model at phase[i] - shift (frame i of the
// segment) against the data, every rotation block, and every body joint in the canonical frame.
// The model's root advances at the clip's own speed, so that a set fitted on several clips at
// slightly different speeds is judged on its postures, not on accumulated drift.
// At the feet (both ankles and both foot leaves): the position error while the data's point
// is on the floor, and each source's skate by its own contacts (foot_contact.h).
struct ErrorSums {
  double angle_sq = 0, pos_sq = 0, stance_sq = 0;
  long angle_n = 0, pos_n = 0, stance_n = 0;
  double data_travel = 0, model_travel = 0, walked = 0;  // metres, summed over the foot points
};
void AccumulateErrors(const ClipData& c, const PostureSpace& space, const PostureSeries& series,
                      const std::vector<double>& phase, double shift, const HeelStrikes& ankles, ErrorSums* e) {
  const motion::Motion& motion = *c.motion;
  const double dt = motion.clip.frame_time;
  std::vector<double> channels(static_cast<size_t>(motion.skeleton.num_channels()));
  Eigen::Matrix3Xd p_data, p_model;
  std::vector<bool> in_body(static_cast<size_t>(motion.skeleton.num_joints()), false);
  for (int i = 0; i < motion.skeleton.num_joints(); ++i) {
    const int parent = motion.skeleton.joint(i).parent;
    in_body[static_cast<size_t>(i)] = i == space.body_root() || (parent >= 0 && in_body[static_cast<size_t>(parent)]);
  }
  std::vector<int> foot_points = {ankles.left_ankle, ankles.right_ankle};
  foot_points.insert(foot_points.end(), c.feet.begin(), c.feet.end());
  const long nf = c.segment.num_frames;
  std::vector<Eigen::Matrix3Xd> data_path(foot_points.size(), Eigen::Matrix3Xd(3, nf));
  std::vector<Eigen::Matrix3Xd> model_path = data_path, steady_path = data_path;
  for (int i = 0; i < c.segment.num_frames; ++i) {
    const double t = i * dt;
    const Eigen::VectorXd q = series.Evaluate(phase[static_cast<size_t>(i)] - shift);
    const Eigen::VectorXd p = c.P.row(i).transpose();
    for (const PostureBlock& b : space.blocks()) {
      if (b.kind == PostureBlock::Kind::kRootPosition) continue;
      const double a = BlockAngle(b, p, q);
      e->angle_sq += a * a;
      ++e->angle_n;
    }
    space.ToChannels(q, c.segment.speed_mps * t, {}, channels);
    motion::ComputeWorldPositions(motion.skeleton, channels, motion.X_WS(), &p_model);
    motion::ComputeWorldPositions(motion.skeleton, motion.clip.frame(c.segment.first_frame + i),
                                  c.segment.frame.X_CW() * motion.X_WS(), &p_data);
    // The data's foot paths as recorded (their skate is the data's own), then everything else
    // compared with the steady gait the model is: the data without its root's slow drift.
    for (size_t k = 0; k < foot_points.size(); ++k) data_path[k].col(i) = p_data.col(foot_points[k]);
    if (c.root_trend.cols() == nf) {
      p_data.topRows<2>().colwise() -= c.root_trend.col(i);
    }
    for (int j = 0; j < motion.skeleton.num_joints(); ++j) {
      if (!in_body[static_cast<size_t>(j)]) continue;
      e->pos_sq += (p_model.col(j) - p_data.col(j)).squaredNorm();
      ++e->pos_n;
    }
    for (size_t k = 0; k < foot_points.size(); ++k) {
      steady_path[k].col(i) = p_data.col(foot_points[k]);
      model_path[k].col(i) = p_model.col(foot_points[k]);
    }
  }
  for (size_t k = 0; k < foot_points.size(); ++k) {
    const std::vector<bool> data_contact = FootContacts(data_path[k]);
    for (long i = 0; i < nf; ++i) {
      if (!data_contact[static_cast<size_t>(i)]) continue;
      e->stance_sq += (model_path[k].col(i) - steady_path[k].col(i)).squaredNorm();
      ++e->stance_n;
    }
    e->data_travel += ContactTravel(data_path[k], data_contact);
    e->model_travel += ContactTravel(model_path[k], FootContacts(model_path[k]));
    e->walked += c.segment.speed_mps * static_cast<double>(nf - 1) * dt;
  }
}

void FillErrors(const ErrorSums& e, GaitFitSummary* s) {
  s->rms_angle_error_deg = std::sqrt(e.angle_sq / static_cast<double>(std::max(1L, e.angle_n))) * 180.0 / std::numbers::pi;
  s->rms_position_error_m = std::sqrt(e.pos_sq / static_cast<double>(std::max(1L, e.pos_n)));
  s->stance_foot_error_m = std::sqrt(e.stance_sq / static_cast<double>(std::max(1L, e.stance_n)));
  s->data_skate_m_per_m = e.walked > 0 ? e.data_travel / e.walked : 0.0;
  s->model_skate_m_per_m = e.walked > 0 ? e.model_travel / e.walked : 0.0;
}

double CompressionRatio(const GaitModel& model, long channel_values) {
  int sines = 0;
  for (const GaitComponent& c : model.components) sines += static_cast<int>(c.harmonics.size());
  const double k = static_cast<double>(model.components.size());
  const double model_numbers = (k + 1) * static_cast<double>(model.space->dimension()) + 2.0 * sines + 2.0;
  return static_cast<double>(channel_values) / model_numbers;
}

std::vector<std::vector<int>> HarmonicSets(const GaitFitOptions& options) {
  return options.harmonics == 0 ? PaperHarmonics(options.num_components)
                                : AllHarmonics(options.num_components, options.harmonics);
}

// With every frame's phase u known, the sines of each component are a linear least-squares fit:
//    a sin(2 pi h u + f) = (a cos f) sin(2 pi h u) + (a sin f) cos(2 pi h u).
// C: (n x K) coefficients; phase: (n); appends K components to `model`, sums SSE and SST.
Status FitSinesAtPhase(const Eigen::MatrixXd& C, const std::vector<double>& phase, const Eigen::MatrixXd& basis,
                       const std::vector<std::vector<int>>& sets, GaitModel* model, double* sse, double* sst) {
  const long n = C.rows();
  for (long k = 0; k < C.cols(); ++k) {
    const std::vector<int>& hs = sets[static_cast<size_t>(k)];
    Eigen::MatrixXd A(n, 2 * static_cast<long>(hs.size()));
    for (long r = 0; r < n; ++r) {
      for (size_t h = 0; h < hs.size(); ++h) {
        const double x = 2.0 * std::numbers::pi * hs[h] * phase[static_cast<size_t>(r)];
        A(r, 2 * static_cast<long>(h)) = std::sin(x);
        A(r, 2 * static_cast<long>(h) + 1) = std::cos(x);
      }
    }
    const Eigen::VectorXd ab = A.colPivHouseholderQr().solve(C.col(k));
    if (!ab.allFinite()) return Error{"sine fit of component " + std::to_string(k + 1) + " is not finite"};
    *sse += (A * ab - C.col(k)).squaredNorm();
    *sst += C.col(k).squaredNorm();
    GaitComponent comp{basis.col(k), hs, {}, {}};
    for (size_t h = 0; h < hs.size(); ++h) {
      const double alpha = ab[2 * static_cast<long>(h)], beta = ab[2 * static_cast<long>(h) + 1];
      comp.amplitude.push_back(std::hypot(alpha, beta));
      comp.phase.push_back(std::atan2(beta, alpha));
    }
    model->components.push_back(std::move(comp));
  }
  return {};
}

}  // namespace

Expected<GaitModel> FitGait(const motion::Motion& motion, const GaitFitOptions& options, GaitFitSummary* summary) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  std::shared_ptr<const PostureSpace> space = options.space;
  Expected<ClipData> clip = PrepareClip(motion, options, &space);
  if (!clip) return std::move(clip).take_error();
  const WalkSegment& seg = clip->segment;
  Expected<Pca> pca = ComputePca(clip->P, options.num_components);
  if (!pca) return std::move(pca).take_error();
  const Eigen::MatrixXd C = (clip->P.rowwise() - pca->mean.transpose()) * pca->basis;  // (n x K)

  GaitModel model;
  model.name = options.name;
  model.space = space;
  model.speed_mps = seg.speed_mps;
  model.mean = pca->mean;
  FourierFitSummary fs;
  std::vector<double> phase = clip->stride_phase;
  if (seg.loop || !phase.empty()) {
    // A seamless loop's period is its length, a take's strides are timed by its heel strikes:
    // with every frame's phase known, the sines are a linear fit.
    model.frequency_hz = seg.loop ? 1.0 / seg.period_s : clip->stride_frequency_hz;
    if (seg.loop) {
      phase = UniformPhase(C.rows(), motion.clip.frame_time, model.frequency_hz, 0.0);
    } else {
      // Phase 0 at the segment's first frame, as for a loop: the alignment below then reports
      // where the left heel strike falls in the segment.
      const double u0 = phase.front();
      for (double& u : phase) u -= u0;
    }
    double sse = 0, sst = 0;
    if (Status st = FitSinesAtPhase(C, phase, pca->basis, HarmonicSets(options), &model, &sse, &sst); !st) {
      return Error{st.error()};
    }
    fs.r2 = sst > 0 ? 1.0 - sse / sst : 1.0;
    fs.converged = true;  // a linear fit has no iterations to fail
  } else {
    FourierFitOptions fo;
    fo.harmonics = HarmonicSets(options);
    // The strikes give the period to within a few frames; searching far from it lets an
    // irregular take's best "period" be several strides (a CMU take fitted at 3 strides).
    fo.min_period_s = std::max(0.2, 0.8 * clip->period_s);
    fo.max_period_s = std::max(fo.min_period_s * 1.01, 1.25 * clip->period_s);
    fo.initial_period_s = clip->period_s;
    Expected<FourierFit> fit = FitFourier(C, motion.clip.frame_time, fo, &fs);
    if (!fit) return Error{"Fourier fit: " + fit.error()};
    model.frequency_hz = fit->omega / (2.0 * std::numbers::pi);
    for (int k = 0; k < options.num_components; ++k) {
      const FourierComponent& fc = fit->components[static_cast<size_t>(k)];
      model.components.push_back({pca->basis.col(k), fc.harmonics, fc.amplitude, fc.phase});
    }
    phase = UniformPhase(C.rows(), motion.clip.frame_time, model.frequency_hz, 0.0);
  }
  Expected<HeelStrikes> strikes = AlignToLeftHeelStrike(&model);
  if (!strikes) return std::move(strikes).take_error();
  const double shift = strikes->left_phase;

  if (summary) {
    GaitFitSummary& s = *summary;
    s = GaitFitSummary{};
    s.first_frame = seg.first_frame;
    s.num_frames = seg.num_frames;
    s.num_cycles = seg.num_cycles;
    s.num_clips = 1;
    s.frequency_hz = model.frequency_hz;
    s.period_s = 1.0 / model.frequency_hz;
    s.speed_mps = model.speed_mps;
    s.variance_explained = pca->variance_explained();
    s.fit_r2 = fs.r2;
    s.fourier = fs;
    s.left_heel_strike_phase = shift;
    ErrorSums e;
    AccumulateErrors(*clip, *space, model.Series(), phase, shift, *strikes, &e);
    FillErrors(e, &s);
    s.compression_ratio = CompressionRatio(model, static_cast<long>(seg.num_frames) * motion.skeleton.num_channels());
  }
  return model;
}

Expected<GaitModel> FitGait(std::span<const motion::Motion* const> clips, const GaitFitOptions& options,
                            GaitFitSummary* summary) {
  if (clips.empty()) return Error{"no clip to fit"};
  if (clips.size() == 1) return FitGait(*clips[0], options, summary);
  std::string why;
  if (!options.IsValid(&why)) return Error{why};

  // 1. Each clip's segment and the gait phase of its frames, 0 at a left heel strike: from its
  //    strikes, or (a loop, or strikes that do not time its strides) from a fit of the clip
  //    alone in the shared posture space, at phase f t - shift.
  std::shared_ptr<const PostureSpace> space = options.space;
  std::vector<ClipData> data;
  std::vector<double> freq;
  std::vector<std::vector<double>> clip_phase;
  GaitFitOptions single = options;
  for (size_t i = 0; i < clips.size(); ++i) {
    const std::string which = "clip " + std::to_string(i + 1) + ": ";
    Expected<ClipData> c = PrepareClip(*clips[i], options, &space);
    if (!c) return Error{which + c.error()};
    std::vector<double> u = c->stride_phase;
    double f = c->stride_frequency_hz;
    if (u.empty()) {
      single.space = space;
      GaitFitSummary one;
      Expected<GaitModel> alone = FitGait(*clips[i], single, &one);
      if (!alone) return Error{which + alone.error()};
      f = alone->frequency_hz;
      u = UniformPhase(c->P.rows(), c->motion->clip.frame_time, f, one.left_heel_strike_phase);
    }
    data.push_back(std::move(c).value());
    freq.push_back(f);
    clip_phase.push_back(std::move(u));
  }

  // 2. Pooled PCA over every clip's postures.
  long n = 0;
  for (const ClipData& c : data) n += c.P.rows();
  Eigen::MatrixXd P(n, space->dimension());
  std::vector<double> phase(static_cast<size_t>(n));
  long row = 0;
  double f_sum = 0, v_sum = 0;
  for (size_t i = 0; i < data.size(); ++i) {
    const ClipData& c = data[i];
    P.middleRows(row, c.P.rows()) = c.P;
    std::copy(clip_phase[i].begin(), clip_phase[i].end(), phase.begin() + row);
    row += c.P.rows();
    f_sum += freq[i] * static_cast<double>(c.P.rows());
    v_sum += c.segment.speed_mps * static_cast<double>(c.P.rows());
  }
  Expected<Pca> pca = ComputePca(P, options.num_components);
  if (!pca) return std::move(pca).take_error();
  const Eigen::MatrixXd C = (P.rowwise() - pca->mean.transpose()) * pca->basis;  // (n x K)

  // 3. With every frame on the common phase, the sines are a linear least-squares fit:
  //    a sin(2 pi h u + f) = (a cos f) sin(2 pi h u) + (a sin f) cos(2 pi h u).
  GaitModel model;
  model.name = options.name;
  model.space = space;
  model.frequency_hz = f_sum / static_cast<double>(n);
  model.speed_mps = v_sum / static_cast<double>(n);
  model.mean = pca->mean;
  double sse = 0, sst = 0;
  if (Status st = FitSinesAtPhase(C, phase, pca->basis, HarmonicSets(options), &model, &sse, &sst); !st) return Error{st.error()};
  // 4. Re-align: the pooled fit's heel strike is near phase 0 but not exactly on it.
  Expected<HeelStrikes> strikes = AlignToLeftHeelStrike(&model);
  if (!strikes) return std::move(strikes).take_error();
  const double realign = strikes->left_phase;

  if (summary) {
    GaitFitSummary& s = *summary;
    s = GaitFitSummary{};
    s.first_frame = data[0].segment.first_frame;
    s.num_clips = static_cast<int>(data.size());
    long channel_values = 0;
    ErrorSums e;
    const PostureSeries series = model.Series();
    for (size_t i = 0; i < data.size(); ++i) {
      const ClipData& c = data[i];
      s.num_frames += c.segment.num_frames;
      s.num_cycles += c.segment.num_cycles;
      channel_values += static_cast<long>(c.segment.num_frames) * c.motion->skeleton.num_channels();
      // Clip i's frames sit at their pooled phase; after re-alignment at that minus realign.
      AccumulateErrors(c, *space, series, clip_phase[i], realign, *strikes, &e);
    }
    s.frequency_hz = model.frequency_hz;
    s.period_s = 1.0 / model.frequency_hz;
    s.speed_mps = model.speed_mps;
    s.variance_explained = pca->variance_explained();
    s.fit_r2 = sst > 0 ? 1.0 - sse / sst : 1.0;
    s.fourier.r2 = s.fit_r2;
    s.left_heel_strike_phase = realign;
    FillErrors(e, &s);
    s.compression_ratio = CompressionRatio(model, channel_values);
  }
  return model;
}

}  // namespace gaitspace::gait
