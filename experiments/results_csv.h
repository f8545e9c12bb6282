// The results of a sweep as CSV, one row per finished point, written so that nothing finished
// is lost (issue 5, "nothing lost").
//
// An optional first line holds the sweep's metadata (sweep_metadata.h: the options that change
// results), then the header. Columns: id, key, w_<gait> for every gait of the set (the set's order), every metric of
// physics::AllMetrics() in that order (empty when not measured), verdict, reasons (joined with
// "; "). Numbers are exact (exact_number.h), so a row read back and written again is the same
// bytes. Fields holding a comma or a quote are quoted (RFC 4180); newlines inside a field
// become spaces, so one row is one line.
//
// The writer appends each row with a single write() and then fsync(), so after a crash or
// kill -9 the file is every finished row plus at most one unterminated last line. The reader
// drops that line and reports where the last complete row ends, so that a resumed writer first
// cuts the file there.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/point_result.h"
#include "experiments/sweep_metadata.h"
#include "gaitspace/base/expected.h"

namespace gaitspace::experiments {

// The header line (no newline) for a set with these gait names.
std::string ResultsCsvHeader(std::span<const std::string> gait_names);
// One row (no newline); asserts the result has num_gaits weights and one slot per metric.
std::string FormatResultRow(const PointResult& result);
// Parses one row (no newline) of a file with `num_gaits` weight columns.
Expected<PointResult> ParseResultRow(std::string_view line, size_t num_gaits);

// The gait names of a header line (its w_<gait> columns). Errors: not a results header.
Expected<std::vector<std::string>> GaitNamesFromHeader(std::string_view header);

struct ResultsCsvContents {
  SweepMetadata metadata;          // empty if the file has no metadata line
  std::vector<std::string> gait_names;
  std::vector<PointResult> rows;   // every complete row, in file order
  uint64_t valid_bytes = 0;        // the header and every complete row end here
  bool dropped_partial_line = false;  // an unterminated last line was dropped
};

// Parses the text of a results CSV (the names taken from its header); errors name `source` and
// the line, as ReadResultsCsv's name the file.
Expected<ResultsCsvContents> ParseResultsCsv(std::string_view text, std::string_view source);
// Reads a results CSV written for these gait names. Errors (naming the file and line): the
// header differs from ResultsCsvHeader(gait_names), a complete row does not parse.
Expected<ResultsCsvContents> ReadResultsCsv(const std::string& path, std::span<const std::string> gait_names);
// The same for any gait set: the names are taken from the header.
Expected<ResultsCsvContents> ReadResultsCsv(const std::string& path);

// Appends rows to a results CSV; each Write is flushed to the disk before it returns.
class ResultsCsvWriter {
 public:
  // A new file with the metadata line (if any) and the header; fails if the file exists.
  static Expected<ResultsCsvWriter> Create(const std::string& path, std::span<const std::string> gait_names,
                                           const SweepMetadata& metadata = {});
  // An existing file cut to `valid_bytes` (ResultsCsvContents::valid_bytes), to append to.
  static Expected<ResultsCsvWriter> Continue(const std::string& path, uint64_t valid_bytes);

  ResultsCsvWriter(ResultsCsvWriter&& other) noexcept;
  ResultsCsvWriter& operator=(ResultsCsvWriter&& other) noexcept;
  ResultsCsvWriter(const ResultsCsvWriter&) = delete;
  ResultsCsvWriter& operator=(const ResultsCsvWriter&) = delete;
  ~ResultsCsvWriter();

  Status Write(const PointResult& result);
  const std::string& path() const { return path_; }

 private:
  ResultsCsvWriter(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  Status WriteLine(const std::string& line);

  std::string path_;
  int fd_ = -1;
};

}  // namespace gaitspace::experiments
