#include "experiments/results_merge.h"

#include <algorithm>
#include <map>

namespace gaitspace::experiments {

Expected<ResultsCsvContents> MergeResults(const std::vector<std::string>& paths) {
  if (paths.empty()) return Error{"merge: no input CSV given"};
  ResultsCsvContents merged;
  std::map<int, std::string> source_of;  // id -> file that holds it
  for (size_t k = 0; k < paths.size(); ++k) {
    const std::string& path = paths[k];
    Expected<ResultsCsvContents> c = ReadResultsCsv(path);
    if (!c) return std::move(c).take_error();
    if (c->dropped_partial_line) return Error{path + ": ends in a torn row (an unfinished shard: --resume it first)"};
    if (k == 0) {
      merged.gait_names = c->gait_names;
      merged.metadata = c->metadata;
      merged.metadata.Erase("shard");
    } else {
      if (c->gait_names != merged.gait_names) {
        return Error{path + ": its header differs from " + paths[0] + "'s (another gait set)"};
      }
      if (const std::optional<std::string> field = FirstMetadataDifference(c->metadata, merged.metadata, "shard")) {
        return Error{MetadataMismatch(path, c->metadata, merged.metadata, *field, " (not a shard of the same sweep as " +
                                                                                     paths[0] + ")")};
      }
    }
    for (PointResult& row : c->rows) {
      const auto [it, fresh] = source_of.emplace(row.id, path);
      if (!fresh) return Error{path + ": id " + std::to_string(row.id) + " is also in " + it->second};
      merged.rows.push_back(std::move(row));
    }
  }
  std::sort(merged.rows.begin(), merged.rows.end(), [](const PointResult& a, const PointResult& b) { return a.id < b.id; });
  for (size_t i = 0; i < merged.rows.size(); ++i) {
    if (merged.rows[i].id != static_cast<int>(i)) {
      return Error{"merge: id " + std::to_string(i) + " is in none of the inputs (a shard missing or unfinished)"};
    }
  }
  return merged;
}

Status WriteResults(const std::string& path, const ResultsCsvContents& contents) {
  Expected<ResultsCsvWriter> w = ResultsCsvWriter::Create(path, contents.gait_names, contents.metadata);
  if (!w) return Error{w.error()};
  for (const PointResult& row : contents.rows) {
    if (Status st = w->Write(row); !st) return st;
  }
  return Status::Ok();
}

}  // namespace gaitspace::experiments
