// gaitspace export OUT.csv --plausible [--min-margin M] -o DIR/ --set SET.json: the physically
// filtered gait set, every plausible blend of a sweep as BVH plus set.json and selection.json
// (experiments/filtered_export.h). Exit 0 written (even if none qualified), 2 bad input.
#include <cstdio>
#include <memory>

#include "cli_util.h"
#include "commands.h"
#include "experiments/filtered_export.h"
#include "gaitspace/motion/bvh_reader.h"

namespace gaitspace::cli {

namespace {

constexpr long long kMaxSetBytes = 1LL << 30;

struct ExportArgs {
  std::string csv;
  bool plausible = false;
  experiments::ExportOptions options;
};

int RunExport(ExportArgs a) {
  if (!a.plausible) return Fail("export: give --plausible (the only selection so far)");
  a.options.csv_path = a.csv;
  if (std::string why; !a.options.IsValid(&why)) return Fail(why);
  Expected<experiments::ResultsCsvContents> csv = experiments::ReadResultsCsv(a.csv);
  if (!csv) return Fail(csv.error());
  Expected<std::string> bytes = base::ReadTextFile(a.options.set_path, kMaxSetBytes);
  if (!bytes) return Fail(bytes.error());
  Expected<gait::GaitSet> set = gait::GaitSetFromJson(*bytes, a.options.set_path);
  if (!set) return Fail(set.error());
  Expected<std::vector<experiments::ExportedBlend>> out = experiments::ExportPlausible(*csv, *set, *bytes, a.options);
  if (!out) return Fail(out.error());
  std::printf("%s: %zu of %zu rows exported (plausible, margin >= %g)\n", a.options.out_dir.c_str(), out->size(),
              csv->rows.size(), a.options.min_margin);
  return kExitOk;
}

}  // namespace

void RegisterExport(CLI::App& app, Runner* run) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* sub = app.add_subcommand("export", "Write every plausible blend of a sweep as BVH plus a gait set");
  sub->add_option("csv", a->csv, "Results CSV of `gaitspace sweep`")->required();
  sub->add_flag("--plausible", a->plausible, "Select the plausible rows");
  sub->add_option("--min-margin", a->options.min_margin, "Least relative distance to every threshold")->capture_default_str();
  sub->add_option("-o,--output", a->options.out_dir, "Output folder (created)")->required();
  sub->add_option("--set", a->options.set_path, "The gait set the sweep judged")->required();
  sub->add_option("--cycles", a->options.cycles, "Strides per BVH")->capture_default_str();
  sub->add_option("--fps", a->options.fps, "Frames per second of the BVH")->capture_default_str();
  sub->add_option("--format", a->options.format,
                  "bvh: BLEND.bvh per blend; gltf: one blends.glb (glTF 2.0), an animation per blend")
      ->capture_default_str()
      ->check(CLI::IsMember({"bvh", "gltf"}));
  sub->callback([a, run] { *run = [a] { return RunExport(*a); }; });
}

}  // namespace gaitspace::cli
