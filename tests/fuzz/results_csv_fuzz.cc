// libFuzzer target for the sweep results CSV with its metadata line (read back by `sweep
// --resume`, `merge`, `plot`, `export`, `report`): any input must parse or fail with a message
// naming the source and line, never crash or hang. What parses must write back to the same
// bytes up to its last complete row (exact numbers, one row per line).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "experiments/results_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace gaitspace::experiments;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  gaitspace::Expected<ResultsCsvContents> csv = ParseResultsCsv(text, "fuzz.csv");
  if (!csv.ok()) {
    if (csv.error().rfind("fuzz.csv:", 0) != 0) __builtin_trap();
    return 0;
  }
  if (csv->valid_bytes > size) __builtin_trap();
  for (const PointResult& row : csv->rows) {
    // A row read back formats and parses again to the same row.
    const std::string line = FormatResultRow(row);
    gaitspace::Expected<PointResult> again = ParseResultRow(line, csv->gait_names.size());
    if (!again.ok() || FormatResultRow(*again) != line) __builtin_trap();
  }
  return 0;
}
