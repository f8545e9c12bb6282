// `gaitspace merge`: the CSVs of a sweep run as shards (--shard i/N) into the one file an
// unsharded run writes, rows in id order (issue 5, item 7).
//
// Every input must have the same header and the same metadata apart from `shard`; the merged
// file has that metadata without `shard`, so it is byte for byte the unsharded run's file.
// Refused: a header or metadata that differs, an id in two inputs, or ids that are not 0..n-1
// (a shard missing or unfinished: --resume it first).
#pragma once

#include <string>
#include <vector>

#include "experiments/results_csv.h"

namespace gaitspace::experiments {

Expected<ResultsCsvContents> MergeResults(const std::vector<std::string>& paths);

// Writes contents as a new results CSV (refused if `path` exists), each row flushed.
Status WriteResults(const std::string& path, const ResultsCsvContents& contents);

}  // namespace gaitspace::experiments
