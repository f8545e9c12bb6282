#include "experiments/weight_shape.h"

#include <charconv>

namespace gaitspace::experiments {

namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

std::string Join(std::span<const std::string> names) {
  std::string all;
  for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
  return all;
}

}  // namespace

const WeightShapeKind* FindWeightShape(std::string_view name) {
  for (const WeightShapeKind& k : AllWeightShapes()) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

std::string WeightShapeFlags(bool plottable_only) {
  std::string all;
  for (const WeightShapeKind& k : AllWeightShapes()) {
    if (plottable_only && k.plot_help.empty()) continue;
    all += (all.empty() ? "--" : ", --") + std::string(k.name);
  }
  return all;
}

std::string PlotShapeChoices() {
  std::vector<std::string> choices;
  for (const WeightShapeKind& k : AllWeightShapes()) {
    if (!k.plot_help.empty()) choices.push_back("--" + std::string(k.name) + " " + std::string(k.argument));
  }
  std::string all;
  for (size_t i = 0; i < choices.size(); ++i) all += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i];
  return all;
}

Expected<WeightShape> WeightShape::Parse(const WeightShapeKind& kind, std::string_view argument) {
  WeightShape s;
  s.kind = &kind;
  const std::string flag = s.Flag(), text(argument);
  if (kind.num_gaits == 0) {
    const char* end = text.data() + text.size();
    const auto [at, ec] = std::from_chars(text.data(), end, s.count);
    if (ec != std::errc() || at != end) return Error{flag + ": '" + text + "' is not " + std::string(kind.argument)};
    if (s.count < 1 || s.count > kMaxPoints) {
      return Error{flag + ": the number of samples must be in 1.." + std::to_string(kMaxPoints)};
    }
    return s;
  }
  size_t start = 0;
  for (size_t at; kind.separator && (at = text.find(kind.separator, start)) != std::string::npos; start = at + 1) {
    s.gaits.push_back(text.substr(start, at - start));
  }
  s.gaits.push_back(text.substr(start));
  bool empty = false;
  for (const std::string& g : s.gaits) empty = empty || g.empty();
  if (static_cast<int>(s.gaits.size()) != kind.num_gaits || empty) {
    return Error{flag + ": '" + text + "' is not " + std::string(kind.argument)};
  }
  for (size_t i = 0; i < s.gaits.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (s.gaits[i] == s.gaits[j]) return Error{flag + ": '" + text + "' names one gait twice"};
    }
  }
  return s;
}

WeightShape WeightShape::OverColumns(const WeightShapeKind& kind, std::span<const std::string> names,
                                     std::span<const int> cols) {
  WeightShape s{&kind, {}, 0};
  for (int c : cols) s.gaits.push_back(names[static_cast<size_t>(c)]);
  return s;
}

std::string WeightShape::Flag() const { return "--" + std::string(kind->name); }

std::string WeightShape::Format() const {
  if (kind->num_gaits == 0) return std::to_string(count);
  std::string text;
  for (const std::string& g : gaits) {
    if (!text.empty()) text += kind->separator;
    text += g;
  }
  return text;
}

std::vector<std::string> WeightShape::Args() const { return {Flag(), Format()}; }

bool WeightShape::IsValid(const WeightRange& range, std::string* error) const {
  if (!kind) return Fail(error, "no weight shape");
  if (kind->num_gaits == 0 && (count < 1 || count > kMaxPoints)) {
    return Fail(error, Flag() + ": the number of samples must be in 1.." + std::to_string(kMaxPoints));
  }
  if (kind->num_gaits > 0 && static_cast<int>(gaits.size()) != kind->num_gaits) {
    return Fail(error, Flag() + ": expected " + std::to_string(kind->num_gaits) + " gait names, got " +
                           std::to_string(gaits.size()));
  }
  std::string why;
  if (!range.IsValid(&why, kind->dims > 0)) return Fail(error, "--range: " + why);
  double points = 1;
  for (int d = 0; d < kind->dims; ++d) points *= range.Count();
  if (points > kMaxPoints) return Fail(error, Flag() + ": more than " + std::to_string(kMaxPoints) + " points");
  return true;
}

Expected<std::vector<int>> WeightShape::Columns(std::span<const std::string> names, std::string_view holder) const {
  std::vector<int> cols;
  for (const std::string& g : gaits) {
    int found = -1;
    for (size_t i = 0; i < names.size(); ++i) {
      if (names[i] == g) found = static_cast<int>(i);
    }
    if (found < 0) {
      return Error{Flag() + ": unknown gait '" + g + "' (the " + std::string(holder) + " has: " + Join(names) + ")"};
    }
    cols.push_back(found);
  }
  return cols;
}

Expected<std::vector<WeightPoint>> WeightShape::Sample(std::span<const std::string> names, const WeightRange& range) const {
  if (std::string why; !IsValid(range, &why)) return Error{why};
  Expected<std::vector<int>> cols = Columns(names);
  if (!cols) return std::move(cols).take_error();
  std::vector<std::vector<double>> weights;
  if (Status st = kind->sample(*cols, names.size(), range, count, &weights); !st) return Error{Flag() + ": " + st.error()};
  std::vector<WeightPoint> points;
  points.reserve(weights.size());
  for (std::vector<double>& w : weights) points.push_back(MakePoint(static_cast<int>(points.size()), names, std::move(w)));
  return points;
}

std::optional<std::array<double, 2>> WeightShape::Locate(std::span<const int> cols, std::span<const double> weights) const {
  for (size_t g = 0; g < weights.size(); ++g) {
    bool named = false;
    for (int c : cols) named = named || static_cast<size_t>(c) == g;
    if (!named && weights[g] != 0) return std::nullopt;
  }
  return kind->locate(cols, weights);
}

}  // namespace gaitspace::experiments
