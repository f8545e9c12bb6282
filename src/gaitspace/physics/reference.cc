#include "gaitspace/physics/reference.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "gaitspace/motion/body_measures.h"

namespace gaitspace::physics {

bool ReferenceOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(dt_s > 0 && dt_s <= 0.1)) return fail("reference dt_s must be in (0, 0.1]");
  if (cycles < 1 || cycles > 100000) return fail("--cycles must be in [1, 100000]");
  if (!(smoothing_s >= 0 && smoothing_s <= 0.5)) return fail("reference smoothing_s must be in [0, 0.5]");
  return cycle.IsValid(error);
}

int Reference::NonFiniteFrames() const {
  int n = 0;
  for (int t = 0; t < num_frames; ++t) {
    if (!qpos.col(t).allFinite() || !qvel.col(t).allFinite() || !qacc.col(t).allFinite()) ++n;
  }
  return n;
}

namespace {

constexpr double kDiffStep = 5e-4;  // s, central differences
constexpr double kEdgeMargin_s = 0.1;  // clip frames kept beyond each end of the segment

// Channels (source frame, SI) of the pose at time t.
using PoseFunction = std::function<void(double t, std::span<double> channels)>;

Expected<Reference> Sample(const Humanoid& humanoid, const mjModel* m, const Eigen::Isometry3d& X_WS,
                           const PoseFunction& pose, double t_begin, double t_end, const ReferenceOptions& o) {
  if (m->nq != humanoid.nq || m->nv != humanoid.nv) return Error{"the model does not belong to the humanoid"};
  Reference r;
  r.dt_s = o.dt_s;
  r.num_frames = static_cast<int>(std::floor((t_end - t_begin) / o.dt_s + 1e-9)) + 1;
  if (r.num_frames < 2) return Error{"the reference is shorter than two samples"};
  r.qpos.resize(m->nq, r.num_frames);
  r.qvel.resize(m->nv, r.num_frames);
  r.qacc.resize(m->nv, r.num_frames);
  std::vector<double> channels(static_cast<size_t>(humanoid.num_channels));
  Eigen::VectorXd q_minus(m->nq), q0(m->nq), q_plus(m->nq), v1(m->nv), v2(m->nv);
  auto qpos_at = [&](double t, Eigen::VectorXd& q) {
    pose(t, channels);
    PoseToQpos(humanoid, m, channels, X_WS, q.data());
  };
  mjModel* mm = const_cast<mjModel*>(m);  // mj_differentiatePos takes a non-const model in 2.2.2
  const double h = kDiffStep;
  for (int i = 0; i < r.num_frames; ++i) {
    const double t = t_begin + i * o.dt_s;
    qpos_at(t - h, q_minus);
    qpos_at(t, q0);
    qpos_at(t + h, q_plus);
    mj_differentiatePos(mm, v1.data(), h, q_minus.data(), q0.data());
    mj_differentiatePos(mm, v2.data(), h, q0.data(), q_plus.data());
    r.qpos.col(i) = q0;
    r.qvel.col(i) = 0.5 * (v1 + v2);
    r.qacc.col(i) = (v2 - v1) / h;
  }
  return r;
}

// Natural cubic spline through rows of Y (n x m) sampled every h; second derivatives M (n x m).
Eigen::MatrixXd SplineSecondDerivatives(const Eigen::MatrixXd& Y, double h) {
  const long n = Y.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, Y.cols());
  if (n < 3) return M;
  // Thomas algorithm on M[i-1] + 4 M[i] + M[i+1] = 6 (Y[i+1] - 2 Y[i] + Y[i-1]) / h^2, M[0] = M[n-1] = 0.
  std::vector<double> c(static_cast<size_t>(n), 0.0);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, Y.cols());
  for (long i = 1; i < n - 1; ++i) {
    const Eigen::RowVectorXd rhs = 6.0 * (Y.row(i + 1) - 2.0 * Y.row(i) + Y.row(i - 1)) / (h * h);
    const double denom = 4.0 - (i > 1 ? c[static_cast<size_t>(i - 1)] : 0.0);
    c[static_cast<size_t>(i)] = 1.0 / denom;
    d.row(i) = rhs / denom;
    if (i > 1) d.row(i) -= d.row(i - 1) / denom;
  }
  for (long i = n - 2; i >= 1; --i) {
    M.row(i) = d.row(i);
    if (i + 1 < n - 1) M.row(i) -= c[static_cast<size_t>(i)] * M.row(i + 1);
  }
  return M;
}

// Gaussian smoothing along rows (sigma in samples), weights renormalised at the ends.
Eigen::MatrixXd Smooth(const Eigen::MatrixXd& Y, double sigma) {
  if (sigma <= 0) return Y;
  const long n = Y.rows();
  const long radius = static_cast<long>(std::ceil(3.0 * sigma));
  std::vector<double> w(static_cast<size_t>(radius + 1));
  for (long k = 0; k <= radius; ++k) w[static_cast<size_t>(k)] = std::exp(-0.5 * (k / sigma) * (k / sigma));
  Eigen::MatrixXd out(n, Y.cols());
  for (long i = 0; i < n; ++i) {
    Eigen::RowVectorXd acc = Eigen::RowVectorXd::Zero(Y.cols());
    double total = 0;
    for (long j = std::max(0L, i - radius); j <= std::min(n - 1, i + radius); ++j) {
      const double wj = w[static_cast<size_t>(std::abs(i - j))];
      acc += wj * Y.row(j);
      total += wj;
    }
    out.row(i) = acc / total;
  }
  return out;
}

// A seamless loop of `length` frames (sub-frame; its rows are frames 0..L-1) played `plays`
// times after the last `before` frames of a play: rows at the clip's frame interval, linearly
// interpolated, across the seam from the last row to the first (row `before` is frame 0).
// Channel angles that come back a whole turn apart are carried on by that turn each play.
Eigen::MatrixXd PlayLoop(const Eigen::MatrixXd& Y, const gait::PostureSpace& space, double length, int plays,
                         int before) {
  const long L = Y.rows();
  const long n = static_cast<long>(std::ceil(plays * length)) + 2 + before;
  Eigen::VectorXd turn = Eigen::VectorXd::Zero(Y.cols());  // per play
  const double gap = std::max(length - static_cast<double>(L - 1), 1e-9);
  for (const gait::PostureBlock& b : space.blocks()) {
    if (b.kind != gait::PostureBlock::Kind::kChannelAngle) continue;
    const double next = Y(L - 1, b.column) + (L > 1 ? (Y(L - 1, b.column) - Y(L - 2, b.column)) * gap : 0.0);
    turn[b.column] = 2.0 * std::numbers::pi * std::round((next - Y(0, b.column)) / (2.0 * std::numbers::pi));
  }
  Eigen::MatrixXd out(n, Y.cols());
  for (long r = 0; r < n; ++r) {
    const double q = static_cast<double>(r - before);
    const double play = std::floor(q / length);
    const double s = q - play * length;  // in [0, length)
    const long i = std::min(static_cast<long>(s), L - 1);
    const double u = s - static_cast<double>(i);
    const Eigen::RowVectorXd a = Y.row(i) + play * turn.transpose();
    const Eigen::RowVectorXd b = i + 1 < L ? Eigen::RowVectorXd(Y.row(i + 1) + play * turn.transpose())
                                           : Eigen::RowVectorXd(Y.row(0) + (play + 1) * turn.transpose());
    const double w = i + 1 < L ? u : u / gap;
    out.row(r) = (1.0 - w) * a + w * b;
  }
  return out;
}

}  // namespace

Expected<Reference> ReferenceFromGait(const Humanoid& humanoid, const mjModel* m, const gait::PostureSeries& series,
                                      const gait::PostureSpace& space, const ReferenceOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  if (!space.skeleton().SameAs(humanoid.skeleton, 1e-9, &why)) return Error{"the gait's skeleton is not the humanoid's: " + why};
  if (series.dimension() != space.dimension()) return Error{"the gait does not match its posture space"};
  if (!(series.frequency_hz > 0) || !std::isfinite(series.frequency_hz)) {
    return Error{"the gait's stride frequency " + std::to_string(series.frequency_hz) + " Hz is not positive"};
  }
  Eigen::VectorXd posture(series.dimension());
  const PoseFunction pose = [&](double t, std::span<double> channels) {
    series.Evaluate(series.frequency_hz * t, posture);
    space.ToChannels(posture, series.speed_mps * t, {}, channels);
  };
  Expected<Reference> r = Sample(humanoid, m, motion::WorldFromSource(space.source().up), pose, 0.0,
                                 options.cycles / series.frequency_hz, options);
  if (!r) return r;
  r->speed_mps = series.speed_mps;
  r->frequency_hz = series.frequency_hz;
  return r;
}

Expected<Reference> ReferenceFromClip(const Humanoid& humanoid, const mjModel* m, const motion::Motion& clip,
                                      const ReferenceOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  Expected<gait::GaitCycles> cycles = gait::FindGaitCyclesOrWholeClip(clip, options.cycle);
  if (!cycles) return std::move(cycles).take_error();
  return ReferenceFromClip(humanoid, m, clip, *cycles, options);
}

Expected<Reference> ReferenceFromClip(const Humanoid& humanoid, const mjModel* m, const motion::Motion& clip,
                                      const gait::GaitCycles& gait_cycles, const ReferenceOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  if (!clip.skeleton.SameAs(humanoid.skeleton, 1e-9, &why)) return Error{"the clip's skeleton is not the humanoid's: " + why};
  const motion::BodyMeasures body = motion::MeasureBody({clip.skeleton, clip.clip}, clip.X_WS());
  if (body.body_root < 0) return Error{"no body root found"};
  const gait::GaitCycles* cycles = &gait_cycles;
  const gait::WalkSegment* seg = &cycles->segment;
  const motion::Motion& source = cycles->Source(clip);  // straightened, or given its travel
  Expected<gait::PostureSpace> space =
      gait::PostureSpace::Create(source, body.body_root, seg->frame, seg->first_frame, seg->num_frames);
  if (!space) return std::move(space).take_error();
  const double dt = clip.clip.frame_time;
  // Frames before the segment (the clip's own, or a loop's previous play) keep the smoothing
  // and the spline's free ends out of the judged time: a truncated window biases velocities
  // and the natural spline forces zero acceleration at its ends (both show as residual force).
  const int margin = static_cast<int>(std::ceil(kEdgeMargin_s / dt));
  int before = 0, after = 0;
  Eigen::MatrixXd raw;
  if (seg->loop) {
    raw = space->FromFrames(source, seg->first_frame, seg->num_frames, seg->frame, seg->speed_mps);
    // A loop of k strides is played for the strides asked and one play more (clear of the
    // end), after the end of a play before it.
    before = std::min(margin, seg->num_frames);
    const int plays = (options.cycles + seg->num_cycles - 1) / seg->num_cycles + 1;
    raw = PlayLoop(raw, *space, cycles->loop_frames, plays, before);
  } else {
    before = std::min(margin, seg->first_frame);
    after = std::min(margin, source.clip.num_frames - seg->first_frame - seg->num_frames);
    raw = space->FromFrames(source, seg->first_frame - before, seg->num_frames + before + after, seg->frame,
                            seg->speed_mps);
  }
  // Rows are counted from `before` frames ahead of the segment; so is the forward offset of
  // clip frames (a loop's rows repeat: its offset runs from the segment's start).
  const double t0 = before * dt;
  const double offset0 = seg->loop ? 0.0 : t0;
  const Eigen::MatrixXd P = Smooth(raw, options.smoothing_s / dt);  // (n x m)
  if (!P.allFinite()) return Error{"non-finite posture in the clip"};
  const Eigen::MatrixXd M = SplineSecondDerivatives(P, dt);
  const long n = P.rows();
  Eigen::VectorXd posture(P.cols());
  const PoseFunction pose = [&](double t, std::span<double> channels) {
    const double s = std::clamp((t + t0) / dt, 0.0, static_cast<double>(n - 1));
    const long i = std::min(static_cast<long>(s), n - 2);
    const double u = s - static_cast<double>(i), w = 1.0 - u;
    posture = (w * P.row(i) + u * P.row(i + 1) +
               (dt * dt / 6.0) * ((w * w * w - w) * M.row(i) + (u * u * u - u) * M.row(i + 1)))
                  .transpose();
    space->ToChannels(posture, seg->speed_mps * (t + offset0), {}, channels);
  };
  // Central differences look h beyond each end: keep clear of the clamped ends.
  const double t_end = std::min((n - 1 - after) * dt - t0, options.cycles * seg->period_s);
  Expected<Reference> r = Sample(humanoid, m, clip.X_WS(), pose, kDiffStep, t_end - kDiffStep, options);
  if (!r) return r;
  r->speed_mps = seg->speed_mps;
  r->frequency_hz = 1.0 / seg->period_s;
  r->gait_rule = cycles->rule;
  return r;
}

}  // namespace gaitspace::physics
