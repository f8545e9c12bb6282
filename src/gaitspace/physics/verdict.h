// The verdict (DESIGN §4): plausible iff every threshold holds on the metrics that were
// measured; each failing metric becomes a reason with its value and threshold. Numerical
// trouble (NaN metrics, MuJoCo warnings, solver failure) makes the verdict "unstable" instead.
//
// The thresholds are one table (DefaultThresholds(), its calibration in docs/calibration.md)
// that a user overrides with a TOML file, one table per metric:
//
//   [id_residual_mean_bw]
//   max = 0.15          # a bound replaces the default's bound of the same kind
//   [tracking_error_deg]
//   max = "off"         # removes that bound
//
// Unknown metrics, unknown keys and values that are neither numbers nor "off" are errors
// naming the file, line and key.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gaitspace/base/expected.h"
#include "gaitspace/physics/metrics.h"

namespace gaitspace::physics {

struct Threshold {
  std::string metric;
  std::optional<double> min;  // plausible needs value >= min
  std::optional<double> max;  // plausible needs value <= max
};

struct ThresholdTable {
  std::vector<Threshold> rows;  // one row per metric
  const Threshold* Find(std::string_view metric) const;
  Threshold* Find(std::string_view metric);
};

// The calibrated defaults (see docs/calibration.md for every margin).
ThresholdTable DefaultThresholds();
// `base` with the overrides of a TOML file (format above).
Expected<ThresholdTable> ReadThresholds(const std::string& path, ThresholdTable base = DefaultThresholds());
Expected<ThresholdTable> ParseThresholds(std::string_view text, std::string_view source_name,
                                         ThresholdTable base = DefaultThresholds());
// The table as TOML, exact: ParseThresholds of it over an empty base gives the same bounds.
std::string FormatThresholds(const ThresholdTable& table);

enum class VerdictKind { kPlausible, kImplausible, kUnstable };
std::string_view VerdictName(VerdictKind kind);  // "plausible", "implausible", "unstable"

struct Verdict {
  VerdictKind kind = VerdictKind::kPlausible;
  // Why not plausible: "id_residual_mean_bw 0.281 > max 0.12", or an instability.
  std::vector<std::string> reasons;
  bool plausible() const { return kind == VerdictKind::kPlausible; }
};

// Judges measured metrics. `instabilities` (e.g. "MuJoCo warning: ...") make it unstable, as
// does any non-finite metric; otherwise every threshold on a measured metric is checked.
Verdict Judge(const MetricSet& metrics, const ThresholdTable& thresholds,
              const std::vector<std::string>& instabilities = {});

}  // namespace gaitspace::physics
