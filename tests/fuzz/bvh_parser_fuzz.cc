// libFuzzer target for the BVH parser: any input must parse or fail with a message naming the
// source and line, never crash, hang or allocate without bound (tests/fuzz/run_fuzzers.sh).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/bvh_writer.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  gaitspace::Expected<gaitspace::motion::BvhDocument> doc = gaitspace::motion::ParseBvh(text, "fuzz");
  if (doc.ok()) {
    // What parses must also write and parse again.
    const std::string again = gaitspace::motion::FormatBvh(*doc);
    if (!gaitspace::motion::ParseBvh(again, "fuzz-rewrite").ok()) __builtin_trap();
  } else if (doc.error().rfind("fuzz:", 0) != 0) {
    __builtin_trap();  // every rejection names the file and line
  }
  return 0;
}
