#include "experiments/results_csv.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <fstream>
#include <sstream>

#include "gaitspace/base/exact_number.h"
#include "gaitspace/physics/metrics.h"

namespace gaitspace::experiments {

namespace {

constexpr size_t kLeadingColumns = 2;   // id, key
constexpr size_t kTrailingColumns = 2;  // verdict, reasons

std::string Field(std::string_view text) {
  std::string clean(text);
  for (char& c : clean) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  if (clean.find_first_of(",\"") == std::string::npos) return clean;
  std::string quoted = "\"";
  for (char c : clean) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

// Splits one line into fields (RFC 4180 quoting); false on an unterminated quote.
bool SplitFields(std::string_view line, std::vector<std::string>* fields) {
  fields->clear();
  std::string cur;
  bool quoted = false, after_quote = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') {
        cur += c;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else {
        quoted = false;
        after_quote = true;
      }
    } else if (c == ',') {
      fields->push_back(std::move(cur));
      cur.clear();
      after_quote = false;
    } else if (c == '"' && cur.empty() && !after_quote) {
      quoted = true;
    } else {
      cur += c;
    }
  }
  if (quoted) return false;
  fields->push_back(std::move(cur));
  return true;
}

std::string JoinReasons(const std::vector<std::string>& reasons) {
  std::string s;
  for (const std::string& r : reasons) s += (s.empty() ? "" : "; ") + r;
  return s;
}

std::vector<std::string> SplitReasons(std::string_view text) {
  std::vector<std::string> out;
  while (!text.empty()) {
    const size_t at = text.find("; ");
    out.emplace_back(text.substr(0, at));
    text = at == std::string_view::npos ? std::string_view() : text.substr(at + 2);
  }
  return out;
}

std::string ErrnoText() { return std::strerror(errno); }

// Appends ",field" (two appends, not "," + field: GCC 12 warns falsely on that, -Wrestrict).
void AddField(std::string* line, std::string_view field) {
  *line += ',';
  *line += field;
}

}  // namespace

std::string ResultsCsvHeader(std::span<const std::string> gait_names) {
  std::string h = "id,key";
  for (const std::string& name : gait_names) AddField(&h, Field("w_" + name));
  for (const physics::MetricInfo& m : physics::AllMetrics()) AddField(&h, m.name);
  AddField(&h, "verdict");
  AddField(&h, "reasons");
  return h;
}

std::string FormatResultRow(const PointResult& r) {
  assert(r.metrics.size() == physics::AllMetrics().size());
  std::string row = std::to_string(r.id);
  AddField(&row, Field(r.key));
  for (double w : r.weights) AddField(&row, base::FormatExact(w));
  for (const std::optional<double>& m : r.metrics) AddField(&row, m ? base::FormatExact(*m) : std::string());
  AddField(&row, Field(std::string(PointVerdictName(r.verdict))));
  AddField(&row, Field(JoinReasons(r.reasons)));
  return row;
}

Expected<PointResult> ParseResultRow(std::string_view line, size_t num_gaits) {
  const size_t num_metrics = physics::AllMetrics().size();
  const size_t want = kLeadingColumns + num_gaits + num_metrics + kTrailingColumns;
  std::vector<std::string> f;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);  // CRLF (a file saved on Windows)
  if (!SplitFields(line, &f)) return Error{"unterminated quote"};
  // What Field() writes: a carriage return inside a field reads as a space, so a row read back
  // formats to what it reads (found by fuzzing: "a;\r" was written "a; ", then read as "a").
  for (std::string& field : f) std::replace(field.begin(), field.end(), '\r', ' ');
  if (f.size() != want) return Error{"expected " + std::to_string(want) + " fields, found " + std::to_string(f.size())};
  PointResult r;
  double id = 0;
  // Range first: converting a double beyond int (or NaN) to int is undefined (found by fuzzing).
  if (!base::ParseExact(f[0], &id) || !(id >= 0 && id <= std::numeric_limits<int>::max()) || id != std::floor(id)) {
    return Error{"id '" + f[0] + "' is not a whole number from 0 to " + std::to_string(std::numeric_limits<int>::max())};
  }
  r.id = static_cast<int>(id);
  r.key = f[1];
  for (size_t i = 0; i < num_gaits; ++i) {
    double w = 0;
    if (!base::ParseExact(f[kLeadingColumns + i], &w)) return Error{"weight '" + f[kLeadingColumns + i] + "' is not a number"};
    r.weights.push_back(w);
  }
  for (size_t i = 0; i < num_metrics; ++i) {
    const std::string& text = f[kLeadingColumns + num_gaits + i];
    if (text.empty()) {
      r.metrics.emplace_back();
      continue;
    }
    double v = 0;
    if (!base::ParseExact(text, &v)) return Error{"metric " + std::string(physics::AllMetrics()[i].name) + " '" + text + "' is not a number"};
    r.metrics.emplace_back(v);
  }
  const std::optional<PointVerdict> verdict = ParsePointVerdict(f[want - 2]);
  if (!verdict) return Error{"verdict '" + f[want - 2] + "' is not plausible, implausible, unstable or error"};
  r.verdict = *verdict;
  r.reasons = SplitReasons(f[want - 1]);
  return r;
}

Expected<std::vector<std::string>> GaitNamesFromHeader(std::string_view header) {
  std::vector<std::string> f;
  if (!SplitFields(header, &f) || f.size() < kLeadingColumns || f[0] != "id" || f[1] != "key") {
    return Error{"not a sweep's results header (expected 'id,key,w_...')"};
  }
  std::vector<std::string> names;
  for (size_t i = kLeadingColumns; i < f.size() && f[i].rfind("w_", 0) == 0; ++i) names.push_back(f[i].substr(2));
  return names;
}

namespace {

// With `names` null the gait names come from the header.
Expected<ResultsCsvContents> ParseCsv(std::string_view text, std::string_view source,
                                      const std::vector<std::string>* names) {
  const std::string where(source);
  ResultsCsvContents out;
  std::string header;
  size_t pos = 0;
  int line_no = 0;
  bool have_header = false;
  while (pos < text.size()) {
    const size_t nl = text.find('\n', pos);
    ++line_no;
    if (nl == std::string_view::npos) {  // the row being written when the writer died
      out.dropped_partial_line = true;
      break;
    }
    std::string_view line = text.substr(pos, nl - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);  // CRLF line ends read as LF
    if (line_no == 1 && line.rfind(kMetadataPrefix, 0) == 0) {
      Expected<SweepMetadata> m = ParseMetadataLine(line);
      if (!m) return Error{where + ":1: " + m.error()};
      out.metadata = std::move(m).value();
    } else if (!have_header) {
      if (names) {
        out.gait_names = *names;
      } else {
        Expected<std::vector<std::string>> n = GaitNamesFromHeader(line);
        if (!n) return Error{where + ":" + std::to_string(line_no) + ": " + n.error()};
        out.gait_names = std::move(n).value();
      }
      header = ResultsCsvHeader(out.gait_names);
      if (line != header) {
        return Error{where + ":" + std::to_string(line_no) +
                     ": the header does not match this sweep's gait set (expected '" + header + "')"};
      }
      have_header = true;
    } else {
      Expected<PointResult> row = ParseResultRow(line, out.gait_names.size());
      if (!row) return Error{where + ":" + std::to_string(line_no) + ": " + row.error()};
      out.rows.push_back(std::move(row).value());
    }
    pos = nl + 1;
    out.valid_bytes = pos;
  }
  if (!have_header) return Error{where + ":" + std::to_string(std::max(line_no, 1)) + ": no header (not a sweep's CSV)"};
  return out;
}

Expected<ResultsCsvContents> ReadCsv(const std::string& path, const std::vector<std::string>* names) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot read"};
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseCsv(ss.str(), path, names);
}

}  // namespace

Expected<ResultsCsvContents> ParseResultsCsv(std::string_view text, std::string_view source) {
  return ParseCsv(text, source, nullptr);
}

Expected<ResultsCsvContents> ReadResultsCsv(const std::string& path, std::span<const std::string> gait_names) {
  const std::vector<std::string> names(gait_names.begin(), gait_names.end());
  return ReadCsv(path, &names);
}

Expected<ResultsCsvContents> ReadResultsCsv(const std::string& path) { return ReadCsv(path, nullptr); }

Expected<ResultsCsvWriter> ResultsCsvWriter::Create(const std::string& path, std::span<const std::string> gait_names,
                                                    const SweepMetadata& metadata) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return Error{path + ": cannot create: " + ErrnoText()};
  ResultsCsvWriter w(path, fd);
  const std::string head = (metadata.empty() ? "" : metadata.Line() + "\n") + ResultsCsvHeader(gait_names);
  if (Status st = w.WriteLine(head); !st) return Error{st.error()};
  return w;
}

Expected<ResultsCsvWriter> ResultsCsvWriter::Continue(const std::string& path, uint64_t valid_bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) return Error{path + ": cannot open: " + ErrnoText()};
  ResultsCsvWriter w(path, fd);
  if (::ftruncate(fd, static_cast<off_t>(valid_bytes)) != 0) return Error{path + ": cannot truncate: " + ErrnoText()};
  return w;
}

ResultsCsvWriter::ResultsCsvWriter(ResultsCsvWriter&& other) noexcept
    : path_(std::move(other.path_)), fd_(other.fd_) {
  other.fd_ = -1;
}

ResultsCsvWriter& ResultsCsvWriter::operator=(ResultsCsvWriter&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

ResultsCsvWriter::~ResultsCsvWriter() {
  if (fd_ >= 0) ::close(fd_);
}

Status ResultsCsvWriter::Write(const PointResult& result) { return WriteLine(FormatResultRow(result)); }

Status ResultsCsvWriter::WriteLine(const std::string& line) {
  const std::string bytes = line + "\n";
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return Error{path_ + ": cannot write: " + ErrnoText()};
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd_) != 0) return Error{path_ + ": cannot flush to disk: " + ErrnoText()};
  return Status::Ok();
}

}  // namespace gaitspace::experiments
