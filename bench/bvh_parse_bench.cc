// Parsing speed of the BVH reader on real clips (target >= 50 MB/s, README).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/bvh_writer.h"
#include "gaitspace/motion/motion.h"

namespace {

std::string SharedClip(const char* name) { return std::string(GAITSPACE_SHARED_CLIPS_DIR) + "/" + name; }

void BM_ParseSharedClip(benchmark::State& state, const char* name) {
  auto text = gaitspace::base::ReadTextFile(SharedClip(name), 1 << 30);
  if (!text) {
    state.SkipWithError(text.error().c_str());
    return;
  }
  for (auto _ : state) {
    auto doc = gaitspace::motion::ParseBvh(*text, name);
    benchmark::DoNotOptimize(doc);
    if (!doc) state.SkipWithError(doc.error().c_str());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(text->size()));
}

void BM_ReadAndNormalise(benchmark::State& state, const char* name) {
  for (auto _ : state) {
    auto m = gaitspace::motion::ReadMotion(SharedClip(name));
    benchmark::DoNotOptimize(m);
    if (!m) state.SkipWithError(m.error().c_str());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(std::filesystem::file_size(SharedClip(name))));
}

void BM_FormatSharedClip(benchmark::State& state, const char* name) {
  auto doc = gaitspace::motion::ReadBvhFile(SharedClip(name));
  if (!doc) {
    state.SkipWithError(doc.error().c_str());
    return;
  }
  size_t bytes = 0;
  for (auto _ : state) {
    std::string text = gaitspace::motion::FormatBvh(*doc);
    bytes = text.size();
    benchmark::DoNotOptimize(text);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes));
}

BENCHMARK_CAPTURE(BM_ParseSharedClip, normal_001, "dataset-2_walk_normal_001.bvh");
BENCHMARK_CAPTURE(BM_ParseSharedClip, elderly_004, "dataset-2_walk_elderly_004.bvh");
BENCHMARK_CAPTURE(BM_ReadAndNormalise, normal_001, "dataset-2_walk_normal_001.bvh");
BENCHMARK_CAPTURE(BM_FormatSharedClip, normal_001, "dataset-2_walk_normal_001.bvh");

}  // namespace

BENCHMARK_MAIN();
