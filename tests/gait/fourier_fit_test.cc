#include "gaitspace/gait/fourier_fit.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "non_finite.h"

namespace gaitspace::gait {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

// A known model: harmonics, amplitudes and phases per component, shared omega.
struct Truth {
  double omega = 0;
  std::vector<std::vector<int>> harmonics;
  std::vector<std::vector<double>> amplitude, phase;
};

Truth PaperTruth(double period_s) {
  return {2 * kPi / period_s, {{1}, {1}, {2}, {2}}, {{1.0}, {0.6}, {0.3}, {0.15}}, {{0.3}, {-2.0}, {1.2}, {3.0}}};
}

// Three harmonics in every component, all present.
Truth ThreeHarmonicTruth(double period_s) {
  return {2 * kPi / period_s,
          AllHarmonics(4, 3),
          {{1.0, 0.4, 0.2}, {0.7, 0.5, 0.1}, {0.2, 0.6, 0.3}, {0.3, 0.1, 0.25}},
          {{0.1, -1.0, 2.5}, {2.0, 0.7, -2.9}, {-0.4, 1.8, 0.0}, {1.1, -2.2, 0.9}}};
}

// Only the fundamental, fitted later with H = 2 or 3: the sub-harmonic trap.
Truth FundamentalOnlyTruth(double period_s) {
  return {2 * kPi / period_s, {{1}, {1}, {1}, {1}}, {{1.0}, {0.6}, {0.4}, {0.2}}, {{0.3}, {-2.0}, {1.2}, {3.0}}};
}

double Model(const Truth& truth, int k, double t) {
  double v = 0;
  for (size_t j = 0; j < truth.harmonics[k].size(); ++j) {
    v += truth.amplitude[k][j] * std::sin(truth.harmonics[k][j] * truth.omega * t + truth.phase[k][j]);
  }
  return v;
}

Eigen::MatrixXd Synthesize(const Truth& truth, int n, double dt) {
  Eigen::MatrixXd c(n, static_cast<int>(truth.harmonics.size()));
  for (int k = 0; k < c.cols(); ++k) {
    for (int i = 0; i < n; ++i) c(i, k) = Model(truth, k, i * dt);
  }
  return c;
}

// Standard normal samples from a fixed-seed mt19937 by Box-Muller (std::normal_distribution is
// implementation-defined; this is the same on every standard library).
class Gaussian {
 public:
  explicit Gaussian(uint32_t seed) : engine_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(engine_()) + 1.0) / 4294967297.0;
    const double u2 = static_cast<double>(engine_()) / 4294967296.0;
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
  }

 private:
  std::mt19937 engine_;
};

// Adds white noise of variance signal variance / snr (power SNR) to every column.
Eigen::MatrixXd AddNoise(const Eigen::MatrixXd& c, double snr, uint32_t seed) {
  Gaussian g(seed);
  const double sigma = std::sqrt(c.squaredNorm() / static_cast<double>(c.size()) / snr);
  Eigen::MatrixXd out = c;
  for (int k = 0; k < c.cols(); ++k) {
    for (int i = 0; i < c.rows(); ++i) out(i, k) += sigma * g();
  }
  return out;
}

double PhaseDistance(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)); }

// The fit equals the truth: omega (relative), amplitudes and phases (modulo 2 pi) to tol.
void ExpectMatches(const FourierFit& fit, const Truth& truth, double tol) {
  EXPECT_NEAR(fit.omega, truth.omega, tol * truth.omega);
  ASSERT_EQ(fit.components.size(), truth.harmonics.size());
  for (size_t k = 0; k < truth.harmonics.size(); ++k) {
    const FourierComponent& c = fit.components[k];
    ASSERT_EQ(c.harmonics, truth.harmonics[k]);
    ASSERT_EQ(c.amplitude.size(), c.harmonics.size());
    ASSERT_EQ(c.phase.size(), c.harmonics.size());
    for (size_t j = 0; j < c.harmonics.size(); ++j) {
      EXPECT_NEAR(c.amplitude[j], std::abs(truth.amplitude[k][j]), tol) << "component " << k << " harmonic " << j;
      const double want = truth.phase[k][j] + (truth.amplitude[k][j] < 0 ? kPi : 0.0);
      EXPECT_LT(PhaseDistance(c.phase[j], want), tol) << "component " << k << " harmonic " << j;
      EXPECT_GT(c.phase[j], -kPi);
      EXPECT_LE(c.phase[j], kPi);
      EXPECT_GE(c.amplitude[j], 0.0);
    }
  }
}

// The error message of a fit that must fail.
std::string FitError(const Eigen::MatrixXd& c, double dt, const FourierFitOptions& o) {
  Expected<FourierFit> fit = FitFourier(c, dt, o);
  EXPECT_FALSE(fit.ok());
  return fit.ok() ? std::string() : fit.error();
}

// Option o is invalid, and both IsValid and FitFourier name `field` in the message.
void ExpectInvalid(const FourierFitOptions& o, const std::string& field) {
  std::string error;
  EXPECT_FALSE(o.IsValid(&error)) << field;
  EXPECT_FALSE(o.IsValid(nullptr)) << field;
  EXPECT_THAT(error, HasSubstr(field)) << error;
  const Eigen::MatrixXd c = Synthesize(PaperTruth(1.1), 800, 0.01);
  EXPECT_THAT(FitError(c, 0.01, o), HasSubstr(field)) << field;
}

TEST(FourierFitTest, RejectsEveryInvalidOption) {
  EXPECT_TRUE(FourierFitOptions{}.IsValid(nullptr));
  FourierFitOptions o;
  o.harmonics = {{1}, {}, {2}, {2}};
  ExpectInvalid(o, "options.harmonics[1]");
  o.harmonics = {{1}, {1}, {0}, {2}};
  ExpectInvalid(o, "options.harmonics[2]");
  o.harmonics = {{1}, {1}, {2}, {-1}};
  ExpectInvalid(o, "options.harmonics[3]");
  o.harmonics = {{65}, {1}, {2}, {2}};
  ExpectInvalid(o, "options.harmonics[0]");
  o.harmonics = {{1, 2, 1}, {1}, {2}, {2}};
  ExpectInvalid(o, "options.harmonics[0]");

  for (double bad : {0.0, -1.0, kNaN, kInf}) {
    o = {};
    o.min_period_s = bad;
    ExpectInvalid(o, "options.min_period_s");
  }
  for (double bad : {0.5, 0.2, kNaN, kInf}) {
    o = {};
    o.max_period_s = bad;
    ExpectInvalid(o, "options.max_period_s");
  }
  for (double bad : {0.49, 3.01, -1.0, kNaN, kInf}) {
    o = {};
    o.initial_period_s = bad;
    ExpectInvalid(o, "options.initial_period_s");
  }
  o = {};
  o.num_starts = 0;
  ExpectInvalid(o, "options.num_starts");
  o = {};
  o.max_iterations = 0;
  ExpectInvalid(o, "options.max_iterations");
}

TEST(FourierFitTest, RejectsInvalidInputs) {
  const FourierFitOptions o;
  const Eigen::MatrixXd c = Synthesize(PaperTruth(1.1), 800, 0.01);
  for (double bad_dt : {0.0, -0.01, kNaN, kInf}) EXPECT_THAT(FitError(c, bad_dt, o), HasSubstr("dt"));
  EXPECT_THAT(FitError(Eigen::MatrixXd(0, 4), 0.01, o), HasSubstr("at least one sample"));
  EXPECT_THAT(FitError(Eigen::MatrixXd(800, 0), 0.01, o), HasSubstr("at least one sample"));

  // K mismatch with the harmonics, and K > 4 without harmonics.
  FourierFitOptions three;
  three.harmonics = {{1}, {1}, {2}};
  EXPECT_THAT(FitError(c, 0.01, three), HasSubstr("3 sets but coefficients have 4 columns"));
  Eigen::MatrixXd five(800, 5);
  five << c, c.col(0);
  EXPECT_THAT(FitError(five, 0.01, o), HasSubstr("K = 5 > 4"));

  // Non-finite values name their position.
  for (double bad : {kNaN, kInf, -kInf}) {
    Eigen::MatrixXd d = c;
    d(17, 2) = bad;
    EXPECT_THAT(FitError(d, 0.01, o), HasSubstr("coefficients(17, 2) is not finite"));
  }

  // Too short for two cycles of min_period_s (0.5 s): 0.99 s of data.
  EXPECT_THAT(FitError(c.topRows(99), 0.01, o), HasSubstr("too short"));
  FourierFitOptions slow;
  slow.min_period_s = 1.0;
  EXPECT_THAT(FitError(c.topRows(150), 0.01, slow), HasSubstr("too short"));

  // All zero.
  EXPECT_THAT(FitError(Eigen::MatrixXd::Zero(800, 4), 0.01, o), HasSubstr("all zero"));

  // A harmonic near the Nyquist frequency: 8 harmonics at 2 Hz = 16 Hz > 0.9 * 15 Hz.
  FourierFitOptions high;
  high.harmonics = AllHarmonics(4, 8);
  EXPECT_THAT(FitError(Synthesize(PaperTruth(1.1), 300, 1.0 / 30), 1.0 / 30, high), HasSubstr("Nyquist"));
}

TEST(FourierFitTest, HarmonicHelpers) {
  EXPECT_EQ(PaperHarmonics(4), (std::vector<std::vector<int>>{{1}, {1}, {2}, {2}}));
  EXPECT_EQ(PaperHarmonics(2), (std::vector<std::vector<int>>{{1}, {1}}));
  EXPECT_TRUE(PaperHarmonics(5).empty());
  EXPECT_EQ(AllHarmonics(2, 3), (std::vector<std::vector<int>>{{1, 2, 3}, {1, 2, 3}}));
}

TEST(FourierFitTest, RecoversExactPaperForm) {
  const Truth truth = PaperTruth(1.13);
  const double dt = 0.01;
  FourierFitSummary summary;
  Expected<FourierFit> fit = FitFourier(Synthesize(truth, 900, dt), dt, {}, &summary);
  ASSERT_TRUE(fit.ok()) << fit.error();
  ExpectMatches(*fit, truth, 1e-6);
  EXPECT_TRUE(summary.converged) << summary.ceres_brief_report;
  EXPECT_GE(summary.starts_tried, 1);
  EXPECT_LE(summary.starts_tried, summary.candidates);
  EXPECT_LE(summary.candidates, 16);
  EXPECT_EQ(summary.starts_failed, 0);
  EXPECT_GT(summary.r2, 1 - 1e-10);
  EXPECT_LT(summary.final_cost, 1e-12);
  EXPECT_LE(summary.final_cost, summary.initial_cost);
  for (const FourierComponent& c : fit->components) EXPECT_GT(c.r2, 1 - 1e-10);
  EXPECT_THAT(summary.BriefReport(), HasSubstr("converged"));
  EXPECT_FALSE(summary.ceres_brief_report.empty());
  // The model evaluates to the data.
  for (int k = 0; k < 4; ++k) {
    for (double t : {0.0, 0.37, 5.5}) EXPECT_NEAR(fit->Evaluate(k, t), Model(truth, k, t), 1e-6);
  }
}

TEST(FourierFitTest, NormalisesAmplitudeSignAndWrapsPhases) {
  Truth truth = PaperTruth(0.9);
  truth.amplitude = {{-1.0}, {0.6}, {-0.3}, {0.15}};
  truth.phase = {{2.5}, {5.0}, {-7.0}, {kPi}};
  const double dt = 1.0 / 120;
  Expected<FourierFit> fit = FitFourier(Synthesize(truth, 900, dt), dt, {});
  ASSERT_TRUE(fit.ok()) << fit.error();
  ExpectMatches(*fit, truth, 1e-6);
  EXPECT_NEAR(fit->components[0].phase[0], 2.5 + kPi - 2 * kPi, 1e-6);
  EXPECT_NEAR(fit->components[1].phase[0], 5.0 - 2 * kPi, 1e-6);
}

TEST(FourierFitTest, TruncatedPaperFormForFewerComponents) {
  const Truth full = PaperTruth(1.4);
  const double dt = 0.01;
  for (int num_k = 1; num_k <= 3; ++num_k) {
    Truth truth = full;
    truth.harmonics.resize(num_k);
    truth.amplitude.resize(num_k);
    truth.phase.resize(num_k);
    Expected<FourierFit> fit = FitFourier(Synthesize(truth, 1000, dt), dt, {});
    ASSERT_TRUE(fit.ok()) << fit.error();
    ExpectMatches(*fit, truth, 1e-6);
  }
}

TEST(FourierFitTest, NoisyDataGivesTheFrequencyAndTheNoiseLevel) {
  const double dt = 0.01;
  for (double period : {0.7, 1.13, 2.2}) {
    const Truth truth = PaperTruth(period);
    const Eigen::MatrixXd clean = Synthesize(truth, static_cast<int>(8 * period / dt), dt);
    const Eigen::MatrixXd noisy = AddNoise(clean, 10.0, 42);
    FourierFitSummary summary;
    Expected<FourierFit> fit = FitFourier(noisy, dt, {}, &summary);
    ASSERT_TRUE(fit.ok()) << fit.error();
    EXPECT_NEAR(fit->omega, truth.omega, 0.005 * truth.omega) << "period " << period;
    // R2 is what the noise leaves: 1 - noise energy / total energy (about 1 - 1/11).
    const double expected_r2 = 1 - (noisy - clean).squaredNorm() / noisy.squaredNorm();
    EXPECT_NEAR(summary.r2, expected_r2, 0.01) << "period " << period;
    EXPECT_NEAR(summary.r2, 10.0 / 11.0, 0.03);
    for (size_t k = 0; k < 4; ++k) EXPECT_NEAR(fit->components[k].amplitude[0], truth.amplitude[k][0], 0.06);
  }
}

TEST(FourierFitTest, ConvergesFromAPoorInitialPeriodOrNone) {
  const double dt = 0.01;
  const Truth truth = PaperTruth(1.2);
  const Eigen::MatrixXd c = AddNoise(Synthesize(truth, 1000, dt), 30.0, 7);
  for (std::optional<double> initial : {std::optional<double>(), std::optional<double>(1.2 * 1.3),
                                        std::optional<double>(1.2 * 0.7), std::optional<double>(1.2)}) {
    FourierFitOptions o;
    o.initial_period_s = initial;
    FourierFitSummary summary;
    Expected<FourierFit> fit = FitFourier(c, dt, o, &summary);
    ASSERT_TRUE(fit.ok()) << fit.error();
    EXPECT_NEAR(2 * kPi / fit->omega, 1.2, 0.002) << "initial " << initial.value_or(0);
    EXPECT_TRUE(summary.converged);
  }
  // Exact data from a 30% wrong initial period: recovered exactly.
  FourierFitOptions o;
  o.initial_period_s = 1.2 * 1.3;
  Expected<FourierFit> fit = FitFourier(Synthesize(truth, 1000, dt), dt, o);
  ASSERT_TRUE(fit.ok()) << fit.error();
  ExpectMatches(*fit, truth, 1e-6);
}

TEST(FourierFitTest, InitialPeriodOnAnFftGridPoint) {
  // White box: 800 samples at 100 fps in paper form use a 16384-point FFT, so the grid holds
  // w = 2 pi j / 163.84 s; an initial period on it makes local and FFT grid points coincide
  // at the minimum.
  const double dt = 0.01;
  const Truth truth = PaperTruth(163.84 / 150);
  FourierFitOptions o;
  o.initial_period_s = 163.84 / 150;
  Expected<FourierFit> fit = FitFourier(Synthesize(truth, 800, dt), dt, o);
  ASSERT_TRUE(fit.ok()) << fit.error();
  ExpectMatches(*fit, truth, 1e-6);
}

TEST(FourierFitTest, RecoversThreeHarmonics) {
  const Truth truth = ThreeHarmonicTruth(1.05);
  const double dt = 0.01;
  FourierFitOptions o;
  o.harmonics = AllHarmonics(4, 3);
  Expected<FourierFit> fit = FitFourier(Synthesize(truth, 700, dt), dt, o);
  ASSERT_TRUE(fit.ok()) << fit.error();
  ExpectMatches(*fit, truth, 1e-6);
}

TEST(FourierFitTest, AvoidsTheSubHarmonicTrap) {
  // A fundamental-only signal fits equally well at w / 2 (H = 2: harmonic 2 of w / 2) and
  // w / 3 (H = 3); the rule returns the shortest period.
  const double dt = 0.01;
  for (int num_h : {2, 3}) {
    for (double period : {0.8, 1.0}) {
      const Truth truth = FundamentalOnlyTruth(period);
      const Eigen::MatrixXd clean = Synthesize(truth, static_cast<int>(6 * period / dt), dt);
      for (double snr : {0.0, 10.0}) {
        const Eigen::MatrixXd c = snr > 0 ? AddNoise(clean, snr, 3) : clean;
        for (std::optional<double> initial : {std::optional<double>(), std::optional<double>(2 * period)}) {
          FourierFitOptions o;
          o.harmonics = AllHarmonics(4, num_h);
          o.initial_period_s = initial;  // the second one points straight into the trap
          Expected<FourierFit> fit = FitFourier(c, dt, o);
          ASSERT_TRUE(fit.ok()) << fit.error();
          EXPECT_NEAR(2 * kPi / fit->omega, period, snr > 0 ? 0.005 * period : 1e-9)
              << "H " << num_h << " period " << period << " snr " << snr;
          if (snr == 0) {
            for (size_t k = 0; k < 4; ++k) {
              EXPECT_NEAR(fit->components[k].amplitude[0], truth.amplitude[k][0], 1e-6);
              for (int j = 1; j < num_h; ++j) EXPECT_NEAR(fit->components[k].amplitude[j], 0.0, 1e-6);
            }
          }
        }
      }
    }
  }
}

TEST(FourierFitTest, ShiftedEvaluatesAsTheOriginalLater) {
  const double dt = 0.01;
  FourierFitOptions o;
  o.harmonics = AllHarmonics(4, 3);
  Expected<FourierFit> fit = FitFourier(Synthesize(ThreeHarmonicTruth(1.05), 700, dt), dt, o);
  ASSERT_TRUE(fit.ok()) << fit.error();
  for (double shift : {0.0, 0.37, -1.9, 12.25}) {
    const FourierFit s = fit->Shifted(shift);
    EXPECT_EQ(s.omega, fit->omega);
    for (int k = 0; k < 4; ++k) {
      for (double t : {0.0, 0.1, 2.7, -3.3}) EXPECT_NEAR(s.Evaluate(k, t), fit->Evaluate(k, t + shift), 1e-12);
      for (double p : s.components[static_cast<size_t>(k)].phase) {
        EXPECT_GT(p, -kPi);
        EXPECT_LE(p, kPi);
      }
    }
  }
  // Shifting by a whole period is the identity (phases modulo 2 pi).
  const FourierFit whole = fit->Shifted(2 * kPi / fit->omega);
  for (size_t k = 0; k < 4; ++k) {
    for (size_t j = 0; j < 3; ++j) {
      EXPECT_LT(PhaseDistance(whole.components[k].phase[j], fit->components[k].phase[j]), 1e-12);
    }
  }
}

TEST(FourierFitTest, WorksAcrossFrameRatesAndDurations) {
  for (double fps : {30.0, 100.0, 120.0}) {
    for (int cycles : {2, 10}) {
      for (double period : {0.5, 1.1, 2.7}) {
        const Truth truth = PaperTruth(period);
        const double dt = 1.0 / fps;
        const int n = static_cast<int>(std::ceil(cycles * period * fps));
        FourierFitSummary summary;
        Expected<FourierFit> fit = FitFourier(Synthesize(truth, n, dt), dt, {}, &summary);
        ASSERT_TRUE(fit.ok()) << fit.error();
        SCOPED_TRACE("fps " + std::to_string(fps) + " cycles " + std::to_string(cycles) + " period " +
                     std::to_string(period));
        ExpectMatches(*fit, truth, 1e-6);
        EXPECT_TRUE(summary.converged);
      }
    }
  }
}

TEST(FourierFitTest, IndependentOfUnits) {
  const Truth truth = PaperTruth(1.3);
  const double dt = 0.01;
  const Eigen::MatrixXd c = Synthesize(truth, 800, dt);
  Expected<FourierFit> ref = FitFourier(c, dt, {});
  ASSERT_TRUE(ref.ok()) << ref.error();
  for (double scale : {1e-100, 1e100}) {
    Expected<FourierFit> fit = FitFourier(c * scale, dt, {});
    ASSERT_TRUE(fit.ok()) << fit.error();
    EXPECT_NEAR(fit->omega, ref->omega, 1e-9 * ref->omega);
    for (size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(fit->components[k].amplitude[0] / scale, ref->components[k].amplitude[0], 1e-9);
      EXPECT_NEAR(fit->components[k].phase[0], ref->components[k].phase[0], 1e-9);
    }
  }
}

TEST(FourierFitTest, IsDeterministic) {
  const double dt = 0.01;
  const Eigen::MatrixXd c = AddNoise(Synthesize(ThreeHarmonicTruth(1.05), 700, dt), 5.0, 11);
  FourierFitOptions o;
  o.harmonics = AllHarmonics(4, 3);
  o.initial_period_s = 1.0;
  Expected<FourierFit> a = FitFourier(c, dt, o);
  Expected<FourierFit> b = FitFourier(c, dt, o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->omega, b->omega);
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(a->components[k].amplitude, b->components[k].amplitude);
    EXPECT_EQ(a->components[k].phase, b->components[k].phase);
  }
}

TEST(FourierFitTest, OneStartAndPeriodsAtTheRangeEnds) {
  const double dt = 0.01;
  FourierFitOptions o;
  o.num_starts = 1;
  for (double period : {0.5, 3.0}) {
    const Truth truth = PaperTruth(period);
    Expected<FourierFit> fit = FitFourier(Synthesize(truth, static_cast<int>(4 * period / dt), dt), dt, o);
    ASSERT_TRUE(fit.ok()) << fit.error();
    ExpectMatches(*fit, truth, 1e-6);
  }
}

}  // namespace
}  // namespace gaitspace::gait
