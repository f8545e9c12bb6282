#include "gaitspace/gait/fourier_fit.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <set>
#include <utility>

#include <ceres/ceres.h>
#include <Eigen/Dense>
#include <unsupported/Eigen/FFT>

namespace gaitspace::gait {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * kPi;
constexpr int kMaxHarmonic = 64;
constexpr int kMinGridPoints = 256;
constexpr int kMaxFftSize = 1 << 21;  // beyond ~2^21 / (4 H) samples the grid thins
constexpr int kMaxSamples = 1 << 24;
constexpr int kLocalGridHalfWidth = 12;   // local grid: +-12 points of a quarter global step
constexpr double kNyquistFraction = 0.9;  // highest modelled frequency <= 0.9 Nyquist
constexpr double kEnergyBound = 0.8;      // grid keeps >= 0.95 of a minimum's energy; margin
constexpr double kTieFraction = 0.01;     // sub-harmonic rule
constexpr double kTieFloor = 1e-9;        // of SST, for noise-free data
constexpr int kResync = 64;               // trig recurrences restart every kResync samples

double WrapPhase(double f) {
  double r = std::remainder(f, kTwoPi);  // [-pi, pi]
  if (r <= -kPi) r += kTwoPi;
  return r;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Fills sin(h phi_i), cos(h phi_i) for h = 1..hmax, phi_i = w (t0 + i dt), into out[2 (h - 1)]
// and out[2 (h - 1) + 1] for each sample, calling row(i, out) once per sample. The fundamental
// is advanced by a rotation and recomputed exactly every kResync samples; harmonics come from
// the angle-addition recurrence.
template <class RowFn>
void ForEachBasisRow(double w, double t0, double dt, int n, int hmax, RowFn&& row) {
  double out[2 * kMaxHarmonic];
  const double step_c = std::cos(w * dt), step_s = std::sin(w * dt);
  double s1 = 0, c1 = 1;
  for (int i = 0; i < n; ++i) {
    if (i % kResync == 0) {
      const double phi = w * (t0 + i * dt);
      s1 = std::sin(phi);
      c1 = std::cos(phi);
    } else {
      const double s = s1 * step_c + c1 * step_s;
      c1 = c1 * step_c - s1 * step_s;
      s1 = s;
    }
    out[0] = s1;
    out[1] = c1;
    for (int h = 2; h <= hmax; ++h) {
      const double sp = out[2 * (h - 2)], cp = out[2 * (h - 2) + 1];
      out[2 * (h - 1)] = sp * c1 + cp * s1;
      out[2 * (h - 1) + 1] = cp * c1 - sp * s1;
    }
    row(i, out);
  }
}

// Components that share one harmonic set share the Gram matrix of their basis.
struct Group {
  std::vector<int> harmonics;
  std::vector<int> components;
  std::vector<int> index;  // basis columns: 2 (h - 1) (sin) and 2 (h - 1) + 1 (cos) per h
  Eigen::MatrixXd gram;
  Eigen::VectorXd b, x;
  // Behind a pointer: Eigen 3.4's LDLT leaves its info member uninitialised until compute(),
  // so moving a fresh one (as vector growth does) reads an indeterminate value.
  std::unique_ptr<Eigen::LDLT<Eigen::MatrixXd>> ldlt;
};

std::vector<Group> MakeGroups(const std::vector<std::vector<int>>& sets) {
  std::vector<Group> groups;
  for (int k = 0; k < static_cast<int>(sets.size()); ++k) {
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return g.harmonics == sets[k]; });
    if (it == groups.end()) {
      Group g;
      g.harmonics = sets[k];
      for (int h : g.harmonics) {
        g.index.push_back(2 * (h - 1));
        g.index.push_back(2 * (h - 1) + 1);
      }
      const int m2 = static_cast<int>(g.index.size());
      g.gram.resize(m2, m2);
      g.b.resize(m2);
      g.x.resize(m2);
      g.ldlt = std::make_unique<Eigen::LDLT<Eigen::MatrixXd>>(m2);
      groups.push_back(std::move(g));
      it = groups.end() - 1;
    }
    it->components.push_back(k);
  }
  return groups;
}

// Projected cost SST - sum_k b_k' G_k^-1 b_k from the full Gram matrix (2 hmax square) and the
// data projections btc (2 hmax x K) over all harmonics 1..hmax. lin, when given, receives the
// linear coefficients of each component (alpha, beta per harmonic of S_k, in S_k's order). A
// numerically singular Gram matrix (frequency near 0 or Nyquist) projects nothing.
template <class Gram, class Btc>
double ProjectedCost(const Gram& gram, const Btc& btc, double sst, std::vector<Group>& groups,
                     std::vector<std::vector<double>>* lin) {
  double cost = sst;
  for (Group& g : groups) {
    const int m2 = static_cast<int>(g.index.size());
    for (int r = 0; r < m2; ++r) {
      for (int c = 0; c < m2; ++c) g.gram(r, c) = gram(g.index[r], g.index[c]);
    }
    Eigen::LDLT<Eigen::MatrixXd>& ldlt = *g.ldlt;
    ldlt.compute(g.gram);
    const bool ok = ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.rcond() > 1e-10;
    for (int k : g.components) {
      if (lin) (*lin)[k].assign(m2, 0.0);
      if (!ok) continue;
      for (int r = 0; r < m2; ++r) g.b(r) = btc(g.index[r], k);
      g.x = ldlt.solve(g.b);
      cost -= g.b.dot(g.x);
      if (lin) std::copy(g.x.data(), g.x.data() + m2, (*lin)[k].begin());
    }
  }
  return std::max(cost, 0.0);
}

// The projected cost evaluated in the time domain, at any frequency, sample i at t0 + i dt.
class DirectProjector {
 public:
  DirectProjector(const Eigen::MatrixXd& c, double t0, double dt, int hmax, double sst,
                  const std::vector<std::vector<int>>& sets)
      : c_(c), t0_(t0), dt_(dt), hmax_(hmax), sst_(sst), groups_(MakeGroups(sets)), basis_(c.rows(), 2 * hmax) {}

  double Cost(double w, std::vector<std::vector<double>>* lin) {
    const int n = static_cast<int>(c_.rows());
    ForEachBasisRow(w, t0_, dt_, n, hmax_, [&](int i, const double* row) {
      for (int j = 0; j < 2 * hmax_; ++j) basis_(i, j) = row[j];
    });
    gram_.noalias() = basis_.transpose() * basis_;
    btc_.noalias() = basis_.transpose() * c_;
    return ProjectedCost(gram_, btc_, sst_, groups_, lin);
  }

 private:
  const Eigen::MatrixXd& c_;
  double t0_, dt_;
  int hmax_;
  double sst_;
  std::vector<Group> groups_;
  Eigen::MatrixXd basis_, gram_, btc_;
};

// The projected cost on the uniform frequency grid theta_j = 2 pi j / m per sample, j in
// [j_lo, j_hi], from one zero-padded FFT of length m per component (time origin at sample 0).
// Returns (w, J(w)) pairs in increasing w.
std::vector<std::pair<double, double>> FftScan(const Eigen::MatrixXd& c, double dt, int hmax, double sst,
                                               const std::vector<std::vector<int>>& sets, int m, int j_lo, int j_hi) {
  const int n = static_cast<int>(c.rows());
  const int num_k = static_cast<int>(c.cols());
  // spectrum[k][b] = sum_i c_k(i) exp(-2 pi i b i / m) for the bins b = h j needed.
  const int max_bin = hmax * j_hi;
  std::vector<std::vector<std::complex<double>>> spectrum(num_k);
  {
    Eigen::FFT<double> fft;
    std::vector<double> in(static_cast<size_t>(m), 0.0);
    std::vector<std::complex<double>> out;
    for (int k = 0; k < num_k; ++k) {
      for (int i = 0; i < n; ++i) in[static_cast<size_t>(i)] = c(i, k);
      fft.fwd(out, in);
      spectrum[k].assign(out.begin(), out.begin() + max_bin + 1);
    }
  }
  std::vector<Group> groups = MakeGroups(sets);
  Eigen::MatrixXd gram(2 * hmax, 2 * hmax), btc(2 * hmax, num_k);
  std::vector<double> csum(static_cast<size_t>(2 * hmax + 1)), ssum(static_cast<size_t>(2 * hmax + 1));
  std::vector<std::pair<double, double>> out;
  out.reserve(static_cast<size_t>(j_hi - j_lo + 1));
  for (int j = j_lo; j <= j_hi; ++j) {
    const double theta = kTwoPi * j / m;
    // Dirichlet sums C(q theta) = sum_i cos(q theta i), S(q theta) = sum_i sin(q theta i).
    csum[0] = n;
    ssum[0] = 0;
    for (int q = 1; q <= 2 * hmax; ++q) {
      const double x = q * theta;
      const double d = std::sin(0.5 * n * x) / std::sin(0.5 * x);
      csum[static_cast<size_t>(q)] = std::cos(0.5 * (n - 1) * x) * d;
      ssum[static_cast<size_t>(q)] = std::sin(0.5 * (n - 1) * x) * d;
    }
    for (int h = 1; h <= hmax; ++h) {
      for (int g = 1; g <= hmax; ++g) {
        const double cd = csum[static_cast<size_t>(std::abs(h - g))], cs = csum[static_cast<size_t>(h + g)];
        const double sd = (h >= g ? 1.0 : -1.0) * ssum[static_cast<size_t>(std::abs(h - g))];
        const double ss = ssum[static_cast<size_t>(h + g)];
        gram(2 * (h - 1), 2 * (g - 1)) = 0.5 * (cd - cs);          // sin h . sin g
        gram(2 * (h - 1) + 1, 2 * (g - 1) + 1) = 0.5 * (cd + cs);  // cos h . cos g
        gram(2 * (h - 1), 2 * (g - 1) + 1) = 0.5 * (ss + sd);      // sin h . cos g
        gram(2 * (g - 1) + 1, 2 * (h - 1)) = 0.5 * (ss + sd);
      }
      for (int k = 0; k < num_k; ++k) {
        const std::complex<double> v = spectrum[k][static_cast<size_t>(h * j)];
        btc(2 * (h - 1), k) = -v.imag();     // sum c sin
        btc(2 * (h - 1) + 1, k) = v.real();  // sum c cos
      }
    }
    out.emplace_back(theta / dt, ProjectedCost(gram, btc, sst, groups, nullptr));
  }
  return out;
}

// Residuals model - data of one component, n samples at times tau_i = t0 + i dt; parameter
// blocks: w (1) and (alpha, beta) per harmonic (2 m). Analytic Jacobian.
class ComponentCost final : public ceres::CostFunction {
 public:
  ComponentCost(const double* data, int n, double t0, double dt, std::vector<int> harmonics)
      : data_(data),
        n_(n),
        t0_(t0),
        dt_(dt),
        harmonics_(std::move(harmonics)),
        hmax_(*std::max_element(harmonics_.begin(), harmonics_.end())) {
    set_num_residuals(n);
    mutable_parameter_block_sizes()->push_back(1);
    mutable_parameter_block_sizes()->push_back(2 * static_cast<int>(harmonics_.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double w = parameters[0][0];
    const double* lin = parameters[1];
    const int m = static_cast<int>(harmonics_.size());
    double* jw = jacobians ? jacobians[0] : nullptr;
    double* jl = jacobians ? jacobians[1] : nullptr;
    ForEachBasisRow(w, t0_, dt_, n_, hmax_, [&](int i, const double* row) {
      const double tau = t0_ + i * dt_;
      double model = 0, dw = 0;
      for (int j = 0; j < m; ++j) {
        const int h = harmonics_[static_cast<size_t>(j)];
        const double s = row[2 * (h - 1)], c = row[2 * (h - 1) + 1];
        const double alpha = lin[2 * j], beta = lin[2 * j + 1];
        model += alpha * s + beta * c;
        dw += h * tau * (alpha * c - beta * s);
        if (jl) {
          jl[i * 2 * m + 2 * j] = s;
          jl[i * 2 * m + 2 * j + 1] = c;
        }
      }
      residuals[i] = model - data_[i];
      if (jw) jw[i] = dw;
    });
    return true;
  }

 private:
  const double* data_;
  int n_;
  double t0_, dt_;
  std::vector<int> harmonics_;
  int hmax_;
};

struct Start {
  double w = 0;
  double cost = 0;  // projected cost at w (scaled units, sum of squares)
  std::vector<std::vector<double>> lin;
};

struct Refined {
  double w = 0;
  double sse = 0;  // scaled units
  std::vector<std::vector<double>> lin;
  ceres::Solver::Summary summary;
};

}  // namespace

std::vector<std::vector<int>> PaperHarmonics(int num_components) {
  if (num_components < 0 || num_components > 4) return {};
  const std::vector<std::vector<int>> paper = {{1}, {1}, {2}, {2}};
  return {paper.begin(), paper.begin() + num_components};
}

std::vector<std::vector<int>> AllHarmonics(int num_components, int num_harmonics) {
  std::vector<int> set;
  for (int h = 1; h <= num_harmonics; ++h) set.push_back(h);
  return std::vector<std::vector<int>>(static_cast<size_t>(std::max(num_components, 0)), set);
}

bool FourierFitOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  for (size_t k = 0; k < harmonics.size(); ++k) {
    const std::string field = "options.harmonics[" + std::to_string(k) + "]";
    if (harmonics[k].empty()) return fail(field + " is empty: each component needs at least one harmonic");
    std::set<int> seen;
    for (int h : harmonics[k]) {
      if (h < 1 || h > kMaxHarmonic) {
        return fail(field + " has harmonic number " + std::to_string(h) + ", outside [1, " +
                    std::to_string(kMaxHarmonic) + "]");
      }
      if (!seen.insert(h).second) return fail(field + " repeats harmonic number " + std::to_string(h));
    }
  }
  if (!std::isfinite(min_period_s) || !(min_period_s > 0)) {
    return fail("options.min_period_s must be finite and > 0, got " + Num(min_period_s));
  }
  if (!std::isfinite(max_period_s) || !(max_period_s > min_period_s)) {
    return fail("options.max_period_s must be finite and > min_period_s (" + Num(min_period_s) + "), got " +
                Num(max_period_s));
  }
  if (initial_period_s &&
      (!std::isfinite(*initial_period_s) || *initial_period_s < min_period_s || *initial_period_s > max_period_s)) {
    return fail("options.initial_period_s must lie in [min_period_s, max_period_s] = [" + Num(min_period_s) + ", " +
                Num(max_period_s) + "], got " + Num(*initial_period_s));
  }
  if (num_starts < 1) return fail("options.num_starts must be >= 1, got " + std::to_string(num_starts));
  if (max_iterations < 1) return fail("options.max_iterations must be >= 1, got " + std::to_string(max_iterations));
  return true;
}

double FourierFit::Evaluate(int k, double t) const {
  assert(k >= 0 && k < static_cast<int>(components.size()));
  const FourierComponent& c = components[static_cast<size_t>(k)];
  double v = 0;
  for (size_t j = 0; j < c.harmonics.size(); ++j)
    v += c.amplitude[j] * std::sin(c.harmonics[j] * omega * t + c.phase[j]);
  return v;
}

FourierFit FourierFit::Shifted(double dt) const {
  FourierFit out = *this;
  for (FourierComponent& c : out.components) {
    for (size_t j = 0; j < c.harmonics.size(); ++j) c.phase[j] = WrapPhase(c.phase[j] + c.harmonics[j] * omega * dt);
  }
  return out;
}

std::string FourierFitSummary::BriefReport() const {
  return "Fourier fit: " + std::string(converged ? "converged" : "NOT converged") + ", R2 " + Num(r2) + ", cost " +
         Num(initial_cost) + " -> " + Num(final_cost) + ", " + std::to_string(starts_tried) + " of " +
         std::to_string(candidates) + " starts refined" +
         (starts_failed ? " (" + std::to_string(starts_failed) + " failed)" : std::string());
}

namespace {

// FitFourier's numbered phases (see the header), sharing the series and what each finds.
class FourierFitter {
 public:
  FourierFitter(const FourierFitOptions& options, double dt, FourierFitSummary* sum)
      : options(options), dt(dt), sum(*sum) {}

  Expected<FourierFit> Run(const Eigen::MatrixXd& coefficients) {
    if (Status st = Prepare(coefficients); !st) return Error{st.error()};
    if (Status st = Scan(); !st) return Error{st.error()};
    ChooseStarts();
    if (Status st = Refine(); !st) return Error{st.error()};
    return Pick();
  }

 private:
  // 0. The options and the series checked; the series scaled to 1 (c).
  Status Prepare(const Eigen::MatrixXd& coefficients) {
    std::string why;
    if (!options.IsValid(&why)) return Error{why};
    if (!std::isfinite(dt) || !(dt > 0)) return Error{"sample interval dt must be finite and > 0, got " + Num(dt)};
    n = static_cast<int>(coefficients.rows());
    num_k = static_cast<int>(coefficients.cols());
    if (n < 1 || num_k < 1) {
      return Error{"coefficients are " + std::to_string(n) + " x " + std::to_string(num_k) +
                   ": need at least one sample and one component"};
    }
    if (n > kMaxSamples) {
      return Error{"series of " + std::to_string(n) + " samples is longer than the supported " +
                   std::to_string(kMaxSamples)};
    }
    sets = options.harmonics;
    if (sets.empty()) {
      if (num_k > 4) {
        return Error{"options.harmonics is empty and K = " + std::to_string(num_k) +
                     " > 4: the paper form covers 4 components; give S_k for every component"};
      }
      sets = PaperHarmonics(num_k);
    }
    if (static_cast<int>(sets.size()) != num_k) {
      return Error{"options.harmonics has " + std::to_string(sets.size()) + " sets but coefficients have " +
                   std::to_string(num_k) + " columns (K)"};
    }
    for (int k = 0; k < num_k; ++k) {
      for (int i = 0; i < n; ++i) {
        if (!std::isfinite(coefficients(i, k))) {
          return Error{"coefficients(" + std::to_string(i) + ", " + std::to_string(k) + ") is not finite"};
        }
      }
    }
    const double duration = n * dt;
    if (duration < 2 * options.min_period_s) {
      return Error{"series of " + std::to_string(n) + " samples (" + Num(duration) +
                   " s) is too short for two cycles of min_period_s = " + Num(options.min_period_s) + " s"};
    }
    hmax = 0;
    for (const std::vector<int>& s : sets) hmax = std::max(hmax, *std::max_element(s.begin(), s.end()));
    w_lo = kTwoPi / std::min(options.max_period_s, duration);
    w_hi = kTwoPi / options.min_period_s;
    if (hmax * w_hi * dt > kNyquistFraction * kPi) {
      return Error{"harmonic " + std::to_string(hmax) + " at min_period_s = " + Num(options.min_period_s) + " s (" +
                   Num(hmax / options.min_period_s) + " Hz) exceeds " + Num(kNyquistFraction) +
                   " of the Nyquist frequency (" + Num(0.5 / dt) + " Hz)"};
    }
    scale = coefficients.cwiseAbs().maxCoeff();
    if (!(scale > 0)) return Error{"coefficients are all zero: nothing to fit"};
    c = coefficients / scale;
    sst_k = c.colwise().squaredNorm().transpose();
    sst = sst_k.sum();
    return Status::Ok();
  }

  Status Scan() {
    // 1. Scan: the FFT grid, plus the dense local grid around initial_period_s.
    const double min_m = std::max(4.0 * hmax * n, kMinGridPoints * kTwoPi / ((w_hi - w_lo) * dt));
    int m = 1;
    while (m < min_m && m < kMaxFftSize) m *= 2;
    while (m < n) m *= 2;
    dw_grid = kTwoPi / (m * dt);
    const int j_lo = static_cast<int>(std::ceil(w_lo / dw_grid));
    const int j_hi = static_cast<int>(std::floor(w_hi / dw_grid));
    grid = FftScan(c, dt, hmax, sst, sets, m, std::max(j_lo, 1), j_hi);
    DirectProjector scan_projector(c, 0.0, dt, hmax, sst, sets);
    w0 = 0;
    if (options.initial_period_s) {
      w0 = std::clamp(kTwoPi / *options.initial_period_s, w_lo, w_hi);
      for (int u = -kLocalGridHalfWidth; u <= kLocalGridHalfWidth; ++u) {
        const double w = w0 + 0.25 * u * dw_grid;
        if (w >= w_lo && w <= w_hi) grid.emplace_back(w, scan_projector.Cost(w, nullptr));
      }
      std::sort(grid.begin(), grid.end());
      // A local point may coincide with an FFT one; neighbours must differ for the parabola.
      grid.erase(std::unique(grid.begin(), grid.end(),
                             [&](const auto& a, const auto& b) { return b.first - a.first < 1e-9 * dw_grid; }),
                 grid.end());
    }
    if (grid.empty()) return Error{"internal: empty frequency grid"};
    return Status::Ok();
  }

  void ChooseStarts() {
    // 2. Starts: local minima of the projected cost, parabola-refined.
    const int num_grid = static_cast<int>(grid.size());
    std::vector<int> minima;
    for (int i = 0; i < num_grid; ++i) {
      const double v = grid[static_cast<size_t>(i)].second;
      const bool left = i == 0 || v <= grid[static_cast<size_t>(i - 1)].second;
      const bool right = i == num_grid - 1 || v < grid[static_cast<size_t>(i + 1)].second;
      if (left && right) minima.push_back(i);
    }
    std::sort(minima.begin(), minima.end(),
              [&](int a, int b) { return grid[static_cast<size_t>(a)].second < grid[static_cast<size_t>(b)].second; });
    std::vector<int> chosen(minima.begin(), minima.begin() + std::min<size_t>(minima.size(), options.num_starts));
    int near_initial = -1;
    if (options.initial_period_s) {
      // The best local minimum within the local window, or else its lowest point.
      const double half = (kLocalGridHalfWidth + 1) * 0.25 * dw_grid;
      for (int i : minima) {
        if (std::abs(grid[static_cast<size_t>(i)].first - w0) <= half) {
          near_initial = i;
          break;
        }
      }
      if (near_initial < 0) {
        for (int i = 0; i < num_grid; ++i) {
          if (std::abs(grid[static_cast<size_t>(i)].first - w0) > half) continue;
          if (near_initial < 0 || grid[static_cast<size_t>(i)].second < grid[static_cast<size_t>(near_initial)].second) {
            near_initial = i;
          }
        }
      }
      if (near_initial >= 0 && std::find(chosen.begin(), chosen.end(), near_initial) == chosen.end()) {
        chosen.push_back(near_initial);
      }
    }

    t_mid = 0.5 * (n - 1) * dt;
    DirectProjector start_projector(c, -t_mid, dt, hmax, sst, sets);
    for (int i : chosen) {
      Start s;
      s.w = grid[static_cast<size_t>(i)].first;
      if (i > 0 && i < num_grid - 1) {
        const double x0 = grid[static_cast<size_t>(i - 1)].first, y0 = grid[static_cast<size_t>(i - 1)].second;
        const double x1 = grid[static_cast<size_t>(i)].first, y1 = grid[static_cast<size_t>(i)].second;
        const double x2 = grid[static_cast<size_t>(i + 1)].first, y2 = grid[static_cast<size_t>(i + 1)].second;
        const double d01 = (y1 - y0) / (x1 - x0), d12 = (y2 - y1) / (x2 - x1);
        const double curv = (d12 - d01) / (x2 - x0);
        if (curv > 0) {
          // The parabola y0 + d01 (x - x0) + curv (x - x0) (x - x1) through the three points has
          // its vertex where d01 + curv (2 x - x0 - x1) = 0.
          const double xv = 0.5 * (x0 + x1) - d01 / (2 * curv);
          if (xv > x0 && xv < x2) s.w = xv;
        }
      }
      s.lin.resize(static_cast<size_t>(num_k));
      s.cost = std::min(start_projector.Cost(s.w, &s.lin), grid[static_cast<size_t>(i)].second);
      starts.push_back(std::move(s));
    }
    std::stable_sort(starts.begin(), starts.end(), [](const Start& a, const Start& b) { return a.cost < b.cost; });
    sum.candidates = static_cast<int>(starts.size());
  }

  Status Refine() {
    // 3. Ceres refinement of each start.
    int num_lin = 0;
    for (const std::vector<int>& s : sets) num_lin += 2 * static_cast<int>(s.size());
    const double tie_fraction = std::max(kTieFraction, 2.0 * std::sqrt(2.0 * num_lin) / (static_cast<double>(n) * num_k));
    tie_tolerance = [this, tie_fraction](double best) { return std::max(tie_fraction * best, kTieFloor * sst); };

    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    solver_options.max_num_iterations = options.max_iterations;
    solver_options.function_tolerance = 1e-12;
    solver_options.parameter_tolerance = 1e-12;
    solver_options.gradient_tolerance = 1e-14;
    solver_options.logging_type = ceres::SILENT;
    solver_options.minimizer_progress_to_stdout = false;
    solver_options.num_threads = 1;

    std::string last_failure;
    best_sse = std::numeric_limits<double>::infinity();
    for (Start& s : starts) {
      if (std::isfinite(best_sse)) {
        const double lower_bound = sst - (sst - s.cost) / kEnergyBound;
        if (lower_bound > best_sse + tie_tolerance(best_sse)) continue;
      }
      Refined r;
      r.w = s.w;
      r.lin = std::move(s.lin);
      ceres::Problem problem;
      for (int k = 0; k < num_k; ++k) {
        problem.AddResidualBlock(new ComponentCost(c.col(k).data(), n, -t_mid, dt, sets[static_cast<size_t>(k)]), nullptr,
                                 &r.w, r.lin[static_cast<size_t>(k)].data());
      }
      problem.SetParameterLowerBound(&r.w, 0, w_lo);
      problem.SetParameterUpperBound(&r.w, 0, w_hi);
      ceres::Solve(solver_options, &problem, &r.summary);
      ++sum.starts_tried;
      bool finite = std::isfinite(r.w) && std::isfinite(r.summary.final_cost);
      for (const std::vector<double>& l : r.lin) {
        for (double v : l) finite = finite && std::isfinite(v);
      }
      if (!r.summary.IsSolutionUsable() || !finite) {
        ++sum.starts_failed;
        last_failure = finite ? r.summary.message : "non-finite parameters or cost";
        continue;
      }
      r.sse = 2 * r.summary.final_cost;
      best_sse = std::min(best_sse, r.sse);
      refined.push_back(std::move(r));
    }
    if (refined.empty()) {
      return Error{"Fourier fit failed numerically: all " + std::to_string(sum.starts_tried) +
                   " Ceres runs failed (last: " + last_failure + ")"};
    }
    return Status::Ok();
  }

  // 4. The fit picked among the refined ones, in the input's scale.
  FourierFit Pick() const {
    // Sub-harmonic rule: the highest w among the fits tied with the best.
    const Refined* pick = nullptr;
    for (const Refined& r : refined) {
      if (r.sse <= best_sse + tie_tolerance(best_sse) && (!pick || r.w > pick->w)) pick = &r;
    }

    FourierFit fit;
    fit.omega = pick->w;
    double sse_total = 0;
    for (int k = 0; k < num_k; ++k) {
      FourierComponent comp;
      comp.harmonics = sets[static_cast<size_t>(k)];
      const std::vector<double>& l = pick->lin[static_cast<size_t>(k)];
      for (size_t j = 0; j < comp.harmonics.size(); ++j) {
        const double alpha = l[2 * j], beta = l[2 * j + 1];
        const double a = std::hypot(alpha, beta);
        comp.amplitude.push_back(a * scale);
        comp.phase.push_back(a > 0 ? WrapPhase(std::atan2(beta, alpha) - comp.harmonics[j] * fit.omega * t_mid) : 0.0);
      }
      double sse = 0;
      for (int i = 0; i < n; ++i) {
        double v = 0;
        for (size_t j = 0; j < comp.harmonics.size(); ++j) {
          v += comp.amplitude[j] / scale * std::sin(comp.harmonics[j] * fit.omega * (i * dt) + comp.phase[j]);
        }
        sse += (v - c(i, k)) * (v - c(i, k));
      }
      sse_total += sse;
      comp.r2 = sst_k(k) > 0 ? 1.0 - sse / sst_k(k) : 1.0;
      fit.components.push_back(std::move(comp));
    }
    sum.converged = pick->summary.termination_type == ceres::CONVERGENCE;
    sum.initial_cost = pick->summary.initial_cost * scale * scale;
    sum.final_cost = pick->summary.final_cost * scale * scale;
    sum.r2 = 1.0 - sse_total / sst;
    sum.ceres_brief_report = pick->summary.BriefReport();
    return fit;
  }

  const FourierFitOptions& options;
  const double dt;
  FourierFitSummary& sum;
  int n = 0, num_k = 0, hmax = 0;
  std::vector<std::vector<int>> sets;  // (num_k) harmonics of each component
  double w_lo = 0, w_hi = 0;           // rad/s, the frequencies searched
  double scale = 0;                    // max |coefficient|
  Eigen::MatrixXd c;                   // (n x num_k) the coefficients / scale
  Eigen::VectorXd sst_k;               // (num_k) sum of squares of each column of c
  double sst = 0;
  double dw_grid = 0, w0 = 0;          // the scan's grid step; the initial period's w (or 0)
  std::vector<std::pair<double, double>> grid;  // (w, projected cost), ascending w
  double t_mid = 0;                    // the series' middle time (the starts' phase origin)
  std::vector<Start> starts;
  std::vector<Refined> refined;
  double best_sse = 0;
  std::function<double(double)> tie_tolerance;  // the sse within which fits are tied
};

}  // namespace

Expected<FourierFit> FitFourier(const Eigen::MatrixXd& coefficients, double dt, const FourierFitOptions& options,
                                FourierFitSummary* summary) {
  FourierFitSummary local_summary;
  FourierFitSummary& sum = summary ? *summary : local_summary;
  sum = FourierFitSummary{};
  return FourierFitter(options, dt, &sum).Run(coefficients);
}

}  // namespace gaitspace::gait
