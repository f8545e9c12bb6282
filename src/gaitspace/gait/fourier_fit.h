// Fourier fit of principal-component coefficient time series (DESIGN §3, Troje 2002).
//
// Input: K mean-removed coefficient series c_k(t_i), t_i = i dt, i = 0..n-1, that share one
// unknown angular frequency w. Model, with one set of harmonic numbers S_k per component:
//
//   c_k(t) = sum_{h in S_k} a_kh sin(h w t + f_kh),   a_kh >= 0, f_kh in (-pi, pi], no constant.
//
// Paper form (Troje 2002, Avrahamy & Shovman 2014): K = 4, S = {1}, {1}, {2}, {2} ("fundamental
// for two, double for two"). Generalisation: S_k = {1..H} for every component.
//
// Method (the problem is linear in the amplitudes and non-convex in w):
//  1. Variable projection scan. For a fixed w, the best alpha sin + beta cos coefficients are a
//     linear least-squares solve; the projected cost J(w) = SST - sum_k b_k' G_k^-1 b_k is
//     scanned on a grid uniform in frequency over periods [min_period_s, min(max_period_s, T)]
//     (T = n dt; a period longer than the series cannot be identified). Neighbouring grid
//     frequencies differ by at most 1 / (4 T H_max) Hz (H_max = the highest harmonic number), so
//     that even the narrowest peak (harmonic H_max: width ~ 1 / (H_max T)) is sampled at least
//     four times and the nearest grid point keeps >= 95% of a tone's projected energy; the grid
//     has at least 256 points. The data projections come from one zero-padded FFT per component
//     (exact DFT values at the grid frequencies), the Gram matrices from closed-form Dirichlet
//     sums, so the scan costs O(K M log M) with M ~ 4 H_max n.
//     With initial_period_s, a dense local grid (4x denser, +-3 global grid steps) is added
//     around it, and the best local minimum near it is always a candidate start.
//  2. Multi-start. The num_starts lowest local minima of J (plus the one near initial_period_s)
//     are refined by a parabola through three grid points and a direct linear solve, then by
//     Ceres (Levenberg-Marquardt, analytic Jacobian, DENSE_NORMAL_CHOLESKY: cheaper than
//     DENSE_QR for these tall, narrow Jacobians and well conditioned here thanks to Jacobi
//     scaling, centred time and data scaled to unit peak) on all parameters: w (bounded to the
//     scanned range) and, per (k, h), the Cartesian pair (alpha, beta) = (a cos f, a sin f).
//     The Cartesian pair is the same model as (amplitude, phase) but without the singularity at
//     a = 0 (a harmonic absent from the data); the time origin is the series midpoint, which
//     decorrelates w from the phases. Starts are refined in order of their projected cost; a
//     start is skipped when even 1/0.8 of its projected energy (the grid guarantees 0.95) could
//     not bring it within the tie tolerance below of the best refined fit. Deterministic: no
//     random numbers anywhere.
//  3. Sub-harmonic rule. With S_k = {1..H}, w / m with every harmonic multiplied by m fits the
//     same data as well as w whenever the multiplied harmonics are still in S_k (e.g. a signal
//     with only the fundamental, fitted with H = 2, at w / 2 using harmonic 2). The fit returned
//     is the one with the highest w (shortest period) among the refined fits whose sum of
//     squared errors is within max(1%, 2 sqrt(2 P) / N) of the best, or within 1e-9 of the total
//     energy SST (noise-free data), where P is the number of linear parameters and N = n K the
//     number of residuals (the typical noise-driven difference between two equally good fits).
//     In words: the shortest period at which the data are (as far as the fit can tell) periodic.
//  Amplitudes come out >= 0 (a negative one flips its phase by pi) and phases are wrapped to
//  (-pi, pi], with the time origin at sample 0.
//
// Data are scaled by their largest magnitude internally, so the fit does not depend on units.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gaitspace/base/expected.h"

namespace gaitspace::gait {

struct FourierFitOptions {
  // S_k, the harmonic numbers of component k (each in [1, 64], no repeats, any order; the
  // fitted components keep this order). Size K, or empty for the paper form truncated to K
  // (K <= 4): {1}, {1}, {2}, {2}.
  std::vector<std::vector<int>> harmonics;
  double min_period_s = 0.5;  // search range for the period 2 pi / w, seconds
  double max_period_s = 3.0;
  // A period estimate (e.g. from EstimateStridePeriod), in [min_period_s, max_period_s]. It
  // adds a dense local grid and a start; the global multi-start still runs.
  std::optional<double> initial_period_s;
  int num_starts = 16;       // local minima of the projected cost refined with Ceres, >= 1
  int max_iterations = 100;  // Ceres iterations per start, >= 1
  // False, with a message naming the bad field, when a field is out of range.
  bool IsValid(std::string* error) const;
};

// The paper form for K <= 4 components ({1}, {1}, {2}, {2} truncated); empty for K > 4.
std::vector<std::vector<int>> PaperHarmonics(int num_components);
// S_k = {1..H} for each of K components.
std::vector<std::vector<int>> AllHarmonics(int num_components, int num_harmonics);

struct FourierComponent {
  std::vector<int> harmonics;     // S_k, size m_k
  std::vector<double> amplitude;  // size m_k, >= 0, units of the input
  std::vector<double> phase;      // size m_k, radians in (-pi, pi], time origin at sample 0
  double r2 = 0;                  // 1 - SSE_k / SST_k, SST_k = sum c_k^2 (1 for an all-zero c_k)
};

struct FourierFit {
  double omega = 0;                          // rad/s, shared by all components
  std::vector<FourierComponent> components;  // size K

  // The model value of component k (0 <= k < K) at time t (seconds from sample 0).
  double Evaluate(int k, double t) const;
  // The same model with time shifted by dt: Shifted(dt).Evaluate(k, t) == Evaluate(k, t + dt).
  // Each phase changes by h w dt (wrapped); used for phase alignment.
  FourierFit Shifted(double dt) const;
};

struct FourierFitSummary {
  bool converged = false;           // Ceres reported CONVERGENCE for the fit returned
  int candidates = 0;               // starts considered (local minima of the projected cost)
  int starts_tried = 0;             // Ceres runs (candidates minus the ones skipped by the bound)
  int starts_failed = 0;            // Ceres runs that failed or gave non-finite values (discarded)
  double initial_cost = 0;          // Ceres cost (1/2 sum of squared residuals, input units) at the
  double final_cost = 0;            // start and at the end of the fit returned
  double r2 = 0;                    // overall: 1 - SSE / SST over all components
  std::string ceres_brief_report;   // Ceres' BriefReport() of the fit returned
  std::string BriefReport() const;  // one line
};

// Fits the model to coefficients (n x K, column k = c_k) sampled every dt seconds. summary
// may be null. Errors: invalid options, dt not finite and > 0, no samples or no column (or more
// than 2^24 samples; beyond about 2^19 / H_max samples the scan grid gets coarser than stated),
// harmonics.size() != K (or K > 4 with empty harmonics), a non-finite value, a series shorter
// than two cycles of min_period_s (n dt < 2 min_period_s), a harmonic that reaches 0.9 of the
// Nyquist frequency at min_period_s, all-zero input, and numerical failure (every Ceres run
// failed or produced NaN).
Expected<FourierFit> FitFourier(const Eigen::MatrixXd& coefficients, double dt, const FourierFitOptions& options,
                                FourierFitSummary* summary = nullptr);

}  // namespace gaitspace::gait
