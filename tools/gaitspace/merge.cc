// gaitspace merge A.csv B.csv ... -o OUT.csv: the shards of a sweep (--shard i/N) as the one
// file an unsharded run writes (experiments/results_merge.h). Exit 0 merged, 2 refused.
#include <cstdio>
#include <memory>

#include "cli_util.h"
#include "commands.h"
#include "experiments/results_merge.h"

namespace gaitspace::cli {

namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out;
};

int RunMerge(const MergeArgs& a) {
  Expected<experiments::ResultsCsvContents> merged = experiments::MergeResults(a.inputs);
  if (!merged) return Fail(merged.error());
  if (Status st = experiments::WriteResults(a.out, *merged); !st) return Fail(st.error());
  std::printf("%s: %zu rows from %zu files\n", a.out.c_str(), merged->rows.size(), a.inputs.size());
  return kExitOk;
}

}  // namespace

void RegisterMerge(CLI::App& app, Runner* run) {
  auto a = std::make_shared<MergeArgs>();
  CLI::App* sub = app.add_subcommand("merge", "Merge the shard CSVs of one sweep into id order");
  sub->add_option("inputs", a->inputs, "Shard CSVs (sweep --shard i/N)")->required();
  sub->add_option("-o,--output", a->out, "Merged CSV (must not exist)")->required();
  sub->callback([a, run] { *run = [a] { return RunMerge(*a); }; });
}

}  // namespace gaitspace::cli
