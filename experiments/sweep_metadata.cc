#include "experiments/sweep_metadata.h"

#include <cstdint>
#include <cstdio>

#include "gaitspace/base/exact_number.h"

namespace gaitspace::experiments {

namespace {

constexpr char kNoBound[] = "~";

std::vector<std::string_view> Split(std::string_view text, char sep) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  for (size_t at; (at = text.find(sep, start)) != std::string_view::npos; start = at + 1) {
    parts.push_back(text.substr(start, at - start));
  }
  parts.push_back(text.substr(start));
  return parts;
}

std::string Bound(const std::optional<double>& b) { return b ? base::FormatExact(*b) : std::string(kNoBound); }

bool ParseBound(std::string_view text, std::optional<double>* b) {
  if (text == kNoBound) {
    b->reset();
    return true;
  }
  double v = 0;
  if (!base::ParseExact(text, &v)) return false;
  *b = v;
  return true;
}

}  // namespace

void SweepMetadata::Set(const std::string& name, const std::string& value) {
  for (auto& [n, v] : fields) {
    if (n == name) {
      v = value;
      return;
    }
  }
  fields.emplace_back(name, value);
}

void SweepMetadata::Erase(std::string_view name) {
  std::erase_if(fields, [&](const auto& f) { return f.first == name; });
}

const std::string* SweepMetadata::Get(std::string_view name) const {
  for (const auto& [n, v] : fields) {
    if (n == name) return &v;
  }
  return nullptr;
}

std::string SweepMetadata::Line() const {
  std::string line(kMetadataPrefix);
  for (const auto& [n, v] : fields) {
    line += ' ';
    line += n;
    line += '=';
    line += v;
  }
  return line;
}

Expected<SweepMetadata> ParseMetadataLine(std::string_view line) {
  if (line.substr(0, kMetadataPrefix.size()) != kMetadataPrefix) return Error{"not a sweep's metadata line"};
  SweepMetadata m;
  for (std::string_view token : Split(line.substr(kMetadataPrefix.size()), ' ')) {
    if (token.empty()) continue;
    const size_t eq = token.find('=');
    if (eq == std::string_view::npos || eq == 0) return Error{"metadata field '" + std::string(token) + "' is not name=value"};
    m.Set(std::string(token.substr(0, eq)), std::string(token.substr(eq + 1)));
  }
  return m;
}

std::string MetadataLabel(std::string_view name) {
  if (name == "cycles") return "--cycles";
  if (name == "set") return "the gait set file (its fingerprint)";
  if (name == "thresholds") return "--thresholds (the threshold table)";
  if (name == "shard") return "--shard";
  if (name == "controller") return "--controller";
  if (name == "mass") return "--mass";
  if (name == "feet") return "--feet";
  return "metadata field '" + std::string(name) + "'";
}

std::optional<std::string> FirstMetadataDifference(const SweepMetadata& a, const SweepMetadata& b,
                                                   std::string_view ignore) {
  for (const SweepMetadata* one : {&a, &b}) {
    const SweepMetadata* other = one == &a ? &b : &a;
    for (const auto& [n, v] : one->fields) {
      if (n == ignore) continue;
      const std::string* w = other->Get(n);
      if (!w || *w != v) return n;
    }
  }
  return std::nullopt;
}

std::string MetadataMismatch(const std::string& path, const SweepMetadata& file, const SweepMetadata& now,
                             const std::string& field, std::string_view what_follows) {
  constexpr size_t kShowUpTo = 24;  // longer values (the threshold table) are named, not shown
  const std::string* a = file.Get(field);
  const std::string* b = now.Get(field);
  std::string msg = path + ": " + MetadataLabel(field) + " differs from the run that wrote it";
  const std::string sa = a ? *a : "none", sb = b ? *b : "none";
  if (sa.size() <= kShowUpTo && sb.size() <= kShowUpTo) msg += " (file " + sa + ", this run " + sb + ")";
  return msg + std::string(what_follows);
}

std::string Fingerprint(std::string_view bytes) {
  // FNV-1a 64-bit: offset basis and prime from Fowler, Noll and Vo (IETF draft-eastlake-fnv).
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + buf;
}

std::string FormatThresholdField(const physics::ThresholdTable& table) {
  std::string s;
  for (const physics::Threshold& t : table.rows) {
    if (!t.min && !t.max) continue;
    if (!s.empty()) s += '|';
    s += t.metric + ":" + Bound(t.min) + ":" + Bound(t.max);
  }
  return s.empty() ? std::string(kNoBound) : s;
}

Expected<physics::ThresholdTable> ParseThresholdField(std::string_view value) {
  physics::ThresholdTable table;
  if (value == kNoBound) return table;
  for (std::string_view row : Split(value, '|')) {
    const std::vector<std::string_view> parts = Split(row, ':');
    physics::Threshold t;
    if (parts.size() != 3 || !physics::FindMetric(parts[0]) || !ParseBound(parts[1], &t.min) ||
        !ParseBound(parts[2], &t.max)) {
      return Error{"thresholds: '" + std::string(row) + "' is not metric:min:max of a known metric"};
    }
    t.metric = std::string(parts[0]);
    table.rows.push_back(std::move(t));
  }
  return table;
}

SweepMetadata MakeSweepMetadata(int cycles, std::string_view set_bytes, const physics::ThresholdTable& thresholds,
                                int shard_index, int shard_count) {
  SweepMetadata m;
  m.Set("cycles", std::to_string(cycles));
  m.Set("set", Fingerprint(set_bytes));
  m.Set("thresholds", FormatThresholdField(thresholds));
  if (shard_count > 1) m.Set("shard", std::to_string(shard_index) + "/" + std::to_string(shard_count));
  return m;
}

Expected<physics::ThresholdTable> MetadataThresholds(const SweepMetadata& metadata) {
  const std::string* t = metadata.Get("thresholds");
  if (!t) return physics::DefaultThresholds();
  return ParseThresholdField(*t);
}

void SetJudgeFields(const std::string& controller, const physics::CheckOptions& check, SweepMetadata* metadata) {
  metadata->Set("controller", controller);
  if (check.humanoid.total_mass_kg != physics::HumanoidOptions{}.total_mass_kg) {
    metadata->Set("mass", base::FormatExact(check.humanoid.total_mass_kg));
  }
  if (!check.contact_cleanup) metadata->Set("feet", "raw");
}

Status ApplyJudgeFields(const SweepMetadata& metadata, physics::CheckOptions* check) {
  if (const std::string* feet = metadata.Get("feet"); feet && *feet == "raw") check->contact_cleanup.reset();
  if (const std::string* mass = metadata.Get("mass")) {
    double kg = 0;
    if (!base::ParseExact(*mass, &kg)) return Error{"metadata mass '" + *mass + "' is not a number"};
    check->humanoid.total_mass_kg = kg;
  }
  return Status::Ok();
}

}  // namespace gaitspace::experiments
