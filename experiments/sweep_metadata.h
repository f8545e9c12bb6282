// The options of a sweep that change its results, kept in the results CSV's first line so
// that --resume and merge refuse a file written with other ones (issue 5, --resume safety):
//
//   # gaitspace-sweep cycles=10 set=fnv1a64:89ab... thresholds=penetration_m:~:0.05|... shard=0/2
//
// Fields are `name=value` separated by one space (values hold no spaces): `cycles` (strides per
// blend), `set` (FNV-1a 64 of the gait-set file's bytes), `thresholds` (the verdict's table
// itself, `metric:min:max` joined by '|', '~' for no bound, exact numbers), `shard` (i/N, only
// when N > 1), `controller` (the forward tier's, or none; set by the sweep command), `mass` and `feet` (the
// humanoid's kg and raw feet, only when not the defaults 70 and clean). The table is stored whole, not hashed, so that plot and export judge margins on
// the thresholds the sweep used. CSV readers skip the line as a comment (pandas: comment='#').
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gaitspace/base/expected.h"
#include "gaitspace/physics/check.h"
#include "gaitspace/physics/verdict.h"

namespace gaitspace::experiments {

inline constexpr std::string_view kMetadataPrefix = "# gaitspace-sweep";

struct SweepMetadata {
  std::vector<std::pair<std::string, std::string>> fields;  // (name, value), in order
  void Set(const std::string& name, const std::string& value);  // replaces or appends
  void Erase(std::string_view name);
  const std::string* Get(std::string_view name) const;
  bool empty() const { return fields.empty(); }
  std::string Line() const;  // no newline
};

// A line that starts with kMetadataPrefix (no newline). Errors: a field that is not name=value.
Expected<SweepMetadata> ParseMetadataLine(std::string_view line);

// How an error names a field: "--cycles", "--thresholds (the threshold table)", ...
std::string MetadataLabel(std::string_view name);

// The first field (by name) that is missing from one or differs, skipping `ignore`; nothing if
// they agree.
std::optional<std::string> FirstMetadataDifference(const SweepMetadata& a, const SweepMetadata& b,
                                                   std::string_view ignore = {});

// One line on a field that differs: "PATH: --cycles differs from the run that wrote it (file 2,
// this run 10)"; `what_follows` ends it (e.g. "; --resume needs the same options").
std::string MetadataMismatch(const std::string& path, const SweepMetadata& file, const SweepMetadata& now,
                             const std::string& field, std::string_view what_follows);

// FNV-1a 64 of the bytes, "fnv1a64:" and 16 hex digits (a fingerprint, not a defence).
std::string Fingerprint(std::string_view bytes);

// The thresholds field's value and back (exact numbers; unbounded rows left out).
std::string FormatThresholdField(const physics::ThresholdTable& table);
Expected<physics::ThresholdTable> ParseThresholdField(std::string_view value);

// The metadata of a sweep: cycles, set fingerprint, thresholds, and shard when count > 1.
SweepMetadata MakeSweepMetadata(int cycles, std::string_view set_bytes, const physics::ThresholdTable& thresholds,
                                int shard_index = 0, int shard_count = 1);

// The judging fields besides cycles and thresholds: `controller` (the forward tier's name, or
// none) always; `mass` and `feet` (raw) only when `check` differs from the defaults (70 kg, feet
// cleaned), so that a sweep with the defaults writes the line it wrote before they were fields.
void SetJudgeFields(const std::string& controller, const physics::CheckOptions& check, SweepMetadata* metadata);
// Those fields applied to `check` (absent: the defaults). Errors: a mass that is not a number.
Status ApplyJudgeFields(const SweepMetadata& metadata, physics::CheckOptions* check);

// The thresholds recorded in a results CSV's metadata, or the defaults when it has none.
Expected<physics::ThresholdTable> MetadataThresholds(const SweepMetadata& metadata);

}  // namespace gaitspace::experiments
