// libFuzzer target for the one-line fields users type or files carry: `--weights` strings
// ("normal=0.5,tired=1.2"), a sweep's metadata line and its thresholds field. Each must parse or
// fail with a message, never crash or hang; a metadata line that parses writes back and parses
// to the same fields.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "experiments/sweep_metadata.h"
#include "gaitspace/gait/gait_blend.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace gaitspace;
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  Expected<std::vector<gait::GaitWeight>> w = gait::ParseWeights(text);
  if (!w.ok() && w.error().empty()) __builtin_trap();

  std::string line(experiments::kMetadataPrefix);
  line.append(text);
  Expected<experiments::SweepMetadata> m = experiments::ParseMetadataLine(line);
  if (m.ok()) {
    Expected<experiments::SweepMetadata> again = experiments::ParseMetadataLine(m->Line());
    if (!again.ok() || again->fields != m->fields) __builtin_trap();
  } else if (m.error().empty()) {
    __builtin_trap();
  }

  Expected<physics::ThresholdTable> t = experiments::ParseThresholdField(text);
  if (!t.ok() && t.error().empty()) __builtin_trap();
  return 0;
}
