// libFuzzer target for the three TOML schemas users write: thresholds (`--thresholds`), weight
// presets (`--presets`) and experiment configs (`experiment`). Each input goes to all three
// parsers: each must accept or reject with a message naming the source, never crash or hang.
// A threshold table that parses must format and parse again to the same bounds.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/experiment_config.h"
#include "experiments/presets.h"
#include "gaitspace/physics/verdict.h"

namespace {

void Check(bool ok, const std::string& error) {
  if (!ok && error.rfind("fuzz.toml", 0) != 0) __builtin_trap();  // every rejection names the file
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace gaitspace;
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  Expected<physics::ThresholdTable> t = physics::ParseThresholds(text, "fuzz.toml");
  Check(t.ok(), t.ok() ? "" : t.error());
  if (t.ok()) {
    // The same bounds, metric by metric (a row without bounds, e.g. an empty [metric] table,
    // is not written back, and means the same as no row).
    Expected<physics::ThresholdTable> again =
        physics::ParseThresholds(physics::FormatThresholds(*t), "fuzz.toml", physics::ThresholdTable{});
    if (!again.ok()) __builtin_trap();
    for (const physics::Threshold& row : t->rows) {
      const physics::Threshold* back = again->Find(row.metric);
      const bool bounded = row.min || row.max;
      if (bounded != (back != nullptr && (back->min || back->max))) __builtin_trap();
      if (bounded && (back->min != row.min || back->max != row.max)) __builtin_trap();
    }
  }

  const std::vector<std::string> names = {"normal", "tired", "happy"};
  Expected<std::vector<experiments::WeightPreset>> p = experiments::ParsePresets(text, "fuzz.toml", names);
  Check(p.ok(), p.ok() ? "" : p.error());
  if (p.ok()) {
    for (const experiments::WeightPreset& preset : *p) {
      if (preset.weights.size() != names.size()) __builtin_trap();
    }
  }

  Expected<experiments::ExperimentConfig> e = experiments::ParseExperimentConfig(text, "fuzz.toml", "/nonexistent", "/nonexistent");
  Check(e.ok(), e.ok() ? "" : e.error());
  return 0;
}
