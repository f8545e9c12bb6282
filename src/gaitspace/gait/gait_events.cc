#include "gaitspace/gait/gait_events.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gaitspace/motion/body_measures.h"
#include "gaitspace/motion/euler.h"
#include "gaitspace/motion/forward_kinematics.h"

namespace gaitspace::gait {

bool GaitEventOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(smoothing_s >= 0.0 && smoothing_s <= 0.5)) return fail("smoothing_s must be in [0, 0.5]");
  if (!(heading_smoothing_s >= 0.0 && heading_smoothing_s <= 2.0)) return fail("heading_smoothing_s must be in [0, 2]");
  if (!(min_step_fraction > 0.0 && min_step_fraction < 1.0)) return fail("min_step_fraction must be in (0, 1)");
  if (!(contact_height_fraction > 0.0 && contact_height_fraction < 0.5)) {
    return fail("contact_height_fraction must be in (0, 0.5)");
  }
  if (!(planted_speed_fraction > 0.0 && planted_speed_fraction <= 10.0)) {
    return fail("planted_speed_fraction must be in (0, 10]");
  }
  return true;
}

std::vector<double> GaussianSmooth(const std::vector<double>& x, double sigma) {
  if (sigma < 0.5 || x.size() < 2) return x;
  sigma = std::min(sigma, static_cast<double>(x.size()));  // a wider kernel is a mean anyway
  const int half = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<double> w(static_cast<size_t>(2 * half + 1));
  for (int k = -half; k <= half; ++k) w[static_cast<size_t>(k + half)] = std::exp(-0.5 * k * k / (sigma * sigma));
  const int n = static_cast<int>(x.size());
  std::vector<double> y(x.size());
  for (int i = 0; i < n; ++i) {
    double s = 0, sw = 0;
    for (int k = std::max(-half, -i); k <= std::min(half, n - 1 - i); ++k) {
      s += w[static_cast<size_t>(k + half)] * x[static_cast<size_t>(i + k)];
      sw += w[static_cast<size_t>(k + half)];
    }
    y[static_cast<size_t>(i)] = s / sw;
  }
  return y;
}

namespace {

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Sub-frame position of the extremum at sample i (parabola through i - 1, i, i + 1).
double Refine(const std::vector<double>& x, int i) {
  const int n = static_cast<int>(x.size());
  if (i <= 0 || i >= n - 1) return i;
  const double y0 = x[static_cast<size_t>(i - 1)], y1 = x[static_cast<size_t>(i)], y2 = x[static_cast<size_t>(i + 1)];
  const double c = y0 - 2.0 * y1 + y2;
  if (c == 0.0) return i;
  return i + std::clamp(0.5 * (y0 - y2) / c, -0.5, 0.5);
}

// Zig-zag extrema with hysteresis `delta`: a maximum is kept once the signal has fallen `delta`
// below it (and a minimum once it has risen `delta` above it), so every kept extremum is at least
// `delta` from its neighbours. Extrema at the first or last sample are not events.
void ZigZag(const std::vector<double>& x, double delta, std::vector<double>* maxima, std::vector<double>* minima) {
  const int n = static_cast<int>(x.size());
  if (n < 3) return;
  int hi = 0, lo = 0;
  int state = 0;  // 0 unknown, +1 looking for a maximum, -1 for a minimum
  for (int i = 1; i < n; ++i) {
    const double v = x[static_cast<size_t>(i)];
    if (state >= 0 && v > x[static_cast<size_t>(hi)]) hi = i;
    if (state <= 0 && v < x[static_cast<size_t>(lo)]) lo = i;
    if (state >= 0 && x[static_cast<size_t>(hi)] - v >= delta) {
      if (hi > 0) maxima->push_back(Refine(x, hi));
      state = -1;
      lo = i;
    } else if (state <= 0 && v - x[static_cast<size_t>(lo)] >= delta) {
      if (lo > 0) minima->push_back(Refine(x, lo));
      state = +1;
      hi = i;
    }
  }
  // The clip may end before the signal has swung a whole `delta` back from its last extremum:
  // keep it if it is inside the clip and the signal has turned by a quarter of that.
  if (state > 0 && hi < n - 2 && x[static_cast<size_t>(hi)] - x[static_cast<size_t>(n - 1)] >= 0.25 * delta) {
    maxima->push_back(Refine(x, hi));
  } else if (state < 0 && lo < n - 2 && x[static_cast<size_t>(n - 1)] - x[static_cast<size_t>(lo)] >= 0.25 * delta) {
    minima->push_back(Refine(x, lo));
  }
}

}  // namespace

Expected<GaitEvents> DetectGaitEvents(const motion::Motion& motion, const GaitEventOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  const int n = motion.clip.num_frames;
  if (n < 3) return Error{"clip of " + std::to_string(n) + " frames has no gait to find"};
  const motion::Skeleton& skel = motion.skeleton;
  const motion::BodyMeasures body = motion::MeasureBody({skel, motion.clip}, motion.X_WS());
  if (body.body_root < 0) return Error{"no body root found"};
  if (body.pelvis < 0 || body.feet.size() != 2) return Error{"no pelvis with two feet found"};
  const double stature = body.standing_height;
  const double dt = motion.clip.frame_time;

  std::vector<Eigen::Matrix3Xd> p(static_cast<size_t>(n));  // (3 x joints) per frame
  for (int f = 0; f < n; ++f)
    motion::ComputeWorldPositions(skel, motion.clip.frame(f), motion.X_WS(), &p[static_cast<size_t>(f)]);

  // Leg chains, pelvis (exclusive) down to the foot leaf.
  std::array<std::vector<int>, 2> chain;
  for (int k = 0; k < 2; ++k) {
    for (int j = body.feet[static_cast<size_t>(k)]; j >= 0 && j != body.pelvis; j = skel.joint(j).parent) {
      chain[static_cast<size_t>(k)].insert(chain[static_cast<size_t>(k)].begin(), j);
    }
    if (chain[static_cast<size_t>(k)].size() < 2) return Error{"a foot hangs straight off the pelvis: no leg found"};
  }
  auto median_over_frames = [&](auto value) {
    std::vector<double> v;
    for (int f = 0; f < n; f += std::max(1, n / 256)) v.push_back(value(p[static_cast<size_t>(f)]));
    return Percentile(std::move(v), 0.5);
  };
  // Hips: the first chain joint at least 3 % of stature from the pelvis (some rigs put a
  // zero-length hip joint at the pelvis); ankles: the leaf's first ancestor whose low level is at
  // least 2.5 % of stature above the floor (toe joints touch it), as phase_alignment.h.
  std::array<int, 2> hip{}, ankle{};
  for (int k = 0; k < 2; ++k) {
    const std::vector<int>& c = chain[static_cast<size_t>(k)];
    hip[static_cast<size_t>(k)] = c.back();
    for (int j : c) {
      const double d =
          median_over_frames([&](const Eigen::Matrix3Xd& q) { return (q.col(j) - q.col(body.pelvis)).norm(); });
      if (d >= 0.03 * stature) {
        hip[static_cast<size_t>(k)] = j;
        break;
      }
    }
    int a = c.size() >= 2 ? c[c.size() - 2] : c.back();
    for (int i = static_cast<int>(c.size()) - 2; i >= 0; --i) {
      a = c[static_cast<size_t>(i)];
      std::vector<double> z(static_cast<size_t>(n));
      for (int f = 0; f < n; ++f) z[static_cast<size_t>(f)] = p[static_cast<size_t>(f)](2, a);
      if (Percentile(std::move(z), 0.05) - body.floor_height >= 0.025 * stature) break;
    }
    ankle[static_cast<size_t>(k)] = a;
    if (a == hip[static_cast<size_t>(k)]) return Error{"a leg has no ankle below its hip"};
  }

  // Heading from the hip line (foot 0 provisionally on the left), unwrapped and low-passed.
  std::vector<double> psi(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) {
    const Eigen::Vector3d l = p[static_cast<size_t>(f)].col(hip[0]) - p[static_cast<size_t>(f)].col(hip[1]);
    psi[static_cast<size_t>(f)] = std::atan2(-l.x(), l.y());  // forward = Rz(-90 deg) of left
    if (f > 0)
      psi[static_cast<size_t>(f)] = motion::WrapNear(psi[static_cast<size_t>(f)], psi[static_cast<size_t>(f - 1)]);
  }
  psi = GaussianSmooth(psi, options.heading_smoothing_s / dt);

  GaitEvents out;
  out.num_frames = n;
  out.frame_time = dt;
  out.stature_m = stature;
  out.body_root = body.body_root;
  out.pelvis = body.pelvis;
  out.p_WP.resize(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) out.p_WP[static_cast<size_t>(f)] = p[static_cast<size_t>(f)].col(body.pelvis).head<2>();

  std::array<std::vector<double>, 2> reach, lateral, height;
  std::array<std::vector<Eigen::Vector2d>, 2> lowest_xy, lowest_v;
  for (int k = 0; k < 2; ++k) {
    std::vector<double>& r = reach[static_cast<size_t>(k)];
    std::vector<double>& y = lateral[static_cast<size_t>(k)];
    std::vector<double>& z = height[static_cast<size_t>(k)];
    r.resize(static_cast<size_t>(n));
    y.resize(static_cast<size_t>(n));
    z.resize(static_cast<size_t>(n));
    lowest_xy[static_cast<size_t>(k)].resize(static_cast<size_t>(n));
    lowest_v[static_cast<size_t>(k)].assign(static_cast<size_t>(n), Eigen::Vector2d::Zero());
    const std::vector<int>& c = chain[static_cast<size_t>(k)];
    const auto first = std::find(c.begin(), c.end(), ankle[static_cast<size_t>(k)]);
    for (int f = 0; f < n; ++f) {
      const Eigen::Matrix3Xd& q = p[static_cast<size_t>(f)];
      const Eigen::Vector2d d = (q.col(ankle[static_cast<size_t>(k)]) - q.col(body.pelvis)).head<2>();
      const double s = psi[static_cast<size_t>(f)];
      r[static_cast<size_t>(f)] = d.x() * std::cos(s) + d.y() * std::sin(s);
      y[static_cast<size_t>(f)] = -d.x() * std::sin(s) + d.y() * std::cos(s);
      double lowest = INFINITY;
      int lowest_joint = *first;
      for (auto it = first; it != c.end(); ++it) {
        if (q(2, *it) < lowest) {
          lowest = q(2, *it);
          lowest_joint = *it;
        }
      }
      lowest_xy[static_cast<size_t>(k)][static_cast<size_t>(f)] = q.col(lowest_joint).head<2>();
      if (n > 1) {
        const int f0 = std::max(0, f - 1), f1 = std::min(n - 1, f + 1);
        lowest_v[static_cast<size_t>(k)][static_cast<size_t>(f)] =
            (p[static_cast<size_t>(f1)].col(lowest_joint) - p[static_cast<size_t>(f0)].col(lowest_joint)).head<2>() /
            ((f1 - f0) * dt);
      }
      z[static_cast<size_t>(f)] = lowest;
    }
    r = GaussianSmooth(r, options.smoothing_s / dt);
    z = GaussianSmooth(z, options.smoothing_s / dt);
  }

  // Which way is forward: a raised foot swings forward relative to the pelvis.
  double swing = 0.0;
  for (int k = 0; k < 2; ++k) {
    const double low = Percentile(height[static_cast<size_t>(k)], 0.05);
    for (int f = 1; f < n; ++f) {
      swing += (reach[static_cast<size_t>(k)][static_cast<size_t>(f)] -
                reach[static_cast<size_t>(k)][static_cast<size_t>(f - 1)]) *
               (height[static_cast<size_t>(k)][static_cast<size_t>(f)] - low);
    }
  }
  if (swing < 0.0) {
    for (double& s : psi) s += std::numbers::pi;
    for (int k = 0; k < 2; ++k) {
      for (double& v : reach[static_cast<size_t>(k)]) v = -v;
      for (double& v : lateral[static_cast<size_t>(k)]) v = -v;
    }
  }
  out.heading = psi;
  double y0 = 0, y1 = 0;
  for (int f = 0; f < n; ++f) {
    y0 += lateral[0][static_cast<size_t>(f)];
    y1 += lateral[1][static_cast<size_t>(f)];
  }
  const int left = y0 >= y1 ? 0 : 1;

  for (int side = 0; side < 2; ++side) {
    const int k = side == 0 ? left : 1 - left;
    FootEvents& fe = out.feet[static_cast<size_t>(side)];
    fe.ankle = ankle[static_cast<size_t>(k)];
    fe.leaf = body.feet[static_cast<size_t>(k)];
    fe.reach_m = reach[static_cast<size_t>(k)];
    fe.p_WL = lowest_xy[static_cast<size_t>(k)];
    fe.v_WL = lowest_v[static_cast<size_t>(k)];
    ZigZag(fe.reach_m, options.min_step_fraction * stature, &fe.strikes, &fe.toe_offs);
    const std::vector<double>& z = height[static_cast<size_t>(k)];
    const double low = Percentile(z, 0.05);
    fe.contact.resize(static_cast<size_t>(n));
    fe.planted.resize(static_cast<size_t>(n));
    for (int f = 0; f < n; ++f) {
      const size_t i = static_cast<size_t>(f);
      fe.contact[i] = z[i] <= low + options.contact_height_fraction * stature;
      fe.planted[i] = fe.contact[i] && fe.v_WL[i].norm() < options.planted_speed_fraction * stature;
    }
  }
  return out;
}

}  // namespace gaitspace::gait
