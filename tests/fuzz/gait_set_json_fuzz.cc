// libFuzzer target for the gait-set JSON reader (`fit`'s SET.json, read by check, blend, sweep,
// export, view): any input must load or fail with a message, never crash, hang or allocate
// without bound, and a rejection names the file; a set that loads must write and load again.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "gaitspace/gait/gait_set.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  gaitspace::Expected<gaitspace::gait::GaitSet> set = gaitspace::gait::GaitSetFromJson(text, "fuzz.json");
  if (set.ok()) {
    const std::string again = gaitspace::gait::GaitSetToJson(*set);
    if (!gaitspace::gait::GaitSetFromJson(again, "fuzz-rewrite.json").ok()) __builtin_trap();
  } else if (set.error().rfind("fuzz.json", 0) != 0) {
    __builtin_trap();  // every rejection names the file (and the JSON path)
  }
  return 0;
}
