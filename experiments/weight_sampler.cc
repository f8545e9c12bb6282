#include "experiments/weight_sampler.h"

#include <cmath>

#include "gaitspace/base/exact_number.h"

namespace gaitspace::experiments {

namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

const char* KindName(SamplerKind kind) {
  switch (kind) {
    case SamplerKind::kLine:
      return "--line";
    case SamplerKind::kDirection:
      return "--direction";
    case SamplerKind::kGrid:
      return "--grid";
    case SamplerKind::kHalton:
      return "--samples";
  }
  return "sampler";
}

size_t ExpectedGaits(SamplerKind kind) {
  switch (kind) {
    case SamplerKind::kLine:
    case SamplerKind::kGrid:
      return 2;
    case SamplerKind::kDirection:
      return 1;
    case SamplerKind::kHalton:
      return 0;
  }
  return 0;
}

constexpr int kPrimes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59,
                           61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};

}  // namespace

std::string PointKey(std::span<const std::string> names, std::span<const double> weights) {
  std::string key;
  for (size_t i = 0; i < names.size() && i < weights.size(); ++i) {
    if (i > 0) key += ',';
    key += names[i] + "=" + base::FormatExact(weights[i]);
  }
  return key;
}

WeightPoint MakePoint(int id, std::span<const std::string> names, std::vector<double> weights) {
  for (double& w : weights) w += 0.0;  // -0 + 0 = +0
  WeightPoint p;
  p.id = id;
  p.key = PointKey(names, weights);
  p.weights = std::move(weights);
  return p;
}

bool WeightRange::IsValid(std::string* error, bool needs_step) const {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return Fail(error, "the range must be finite");
  if (lo > hi) return Fail(error, "the range " + base::FormatExact(lo) + ":" + base::FormatExact(hi) + " is empty (LO > HI)");
  if (!needs_step) return true;
  if (!(step > 0) || !std::isfinite(step)) return Fail(error, "the step must be a positive number");
  if ((hi - lo) / step + 1 > kMaxPoints) {
    return Fail(error, "range / step gives more than " + std::to_string(kMaxPoints) + " points");
  }
  return true;
}

int WeightRange::Count() const { return static_cast<int>(std::floor((hi - lo) / step + 1e-9)) + 1; }

double WeightRange::At(int i) const { return lo + i * step; }

Status ParseInterval(std::string_view text, std::string_view what, WeightRange* range) {
  const size_t colon = text.find(':', text.empty() ? 0 : 1);  // "-1:2": skip a leading sign
  double lo = 0, hi = 0;
  if (colon == std::string_view::npos || !base::ParseExact(text.substr(0, colon), &lo) ||
      !base::ParseExact(text.substr(colon + 1), &hi)) {
    return Error{std::string(what) + ": '" + std::string(text) + "' is not LO:HI"};
  }
  range->lo = lo;
  range->hi = hi;
  return Status::Ok();
}

bool SamplerOptions::IsValid(std::string* error) const {
  const std::string what = KindName(kind);
  if (gaits.size() != ExpectedGaits(kind)) {
    return Fail(error, what + ": expected " + std::to_string(ExpectedGaits(kind)) + " gait names, got " +
                           std::to_string(gaits.size()));
  }
  if (kind == SamplerKind::kGrid && gaits[0] == gaits[1]) return Fail(error, what + ": the two gaits must differ");
  if (kind == SamplerKind::kLine && gaits[0] == gaits[1]) return Fail(error, what + ": A and B must differ");
  std::string why;
  if (!range.IsValid(&why, kind != SamplerKind::kHalton)) return Fail(error, "--range: " + why);
  if (kind == SamplerKind::kHalton && (count < 1 || count > kMaxPoints)) {
    return Fail(error, what + ": the number of samples must be in 1.." + std::to_string(kMaxPoints));
  }
  if (kind == SamplerKind::kGrid && static_cast<double>(range.Count()) * range.Count() > kMaxPoints) {
    return Fail(error, what + ": more than " + std::to_string(kMaxPoints) + " points");
  }
  return true;
}

double RadicalInverse(unsigned long long index, int base) {
  double result = 0.0;
  double scale = 1.0 / base;
  while (index > 0) {
    result += static_cast<double>(index % static_cast<unsigned long long>(base)) * scale;
    index /= static_cast<unsigned long long>(base);
    scale /= base;
  }
  return result;
}

Expected<std::vector<WeightPoint>> SamplePoints(std::span<const std::string> set_names, const SamplerOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  std::vector<int> index;
  for (const std::string& name : options.gaits) {
    int found = -1;
    for (size_t i = 0; i < set_names.size(); ++i) {
      if (set_names[i] == name) found = static_cast<int>(i);
    }
    if (found < 0) {
      std::string names;
      for (const std::string& n : set_names) names += (names.empty() ? "" : ", ") + n;
      return Error{std::string(KindName(options.kind)) + ": unknown gait '" + name + "' (the set has: " + names + ")"};
    }
    index.push_back(found);
  }
  const size_t n = set_names.size();
  if (options.kind == SamplerKind::kHalton && n > std::size(kPrimes)) {
    return Error{"--samples: at most " + std::to_string(std::size(kPrimes)) + " gaits"};
  }
  const WeightRange& r = options.range;
  std::vector<WeightPoint> points;
  auto add = [&](std::vector<double> w) {
    points.push_back(MakePoint(static_cast<int>(points.size()), set_names, std::move(w)));
  };
  switch (options.kind) {
    case SamplerKind::kLine:
      for (int i = 0; i < r.Count(); ++i) {
        std::vector<double> w(n, 0.0);
        const double t = r.At(i);
        w[static_cast<size_t>(index[0])] = 1.0 - t;
        w[static_cast<size_t>(index[1])] = t;
        add(std::move(w));
      }
      break;
    case SamplerKind::kDirection:
      for (int i = 0; i < r.Count(); ++i) {
        std::vector<double> w(n, 0.0);
        w[static_cast<size_t>(index[0])] = r.At(i);
        add(std::move(w));
      }
      break;
    case SamplerKind::kGrid:
      for (int i = 0; i < r.Count(); ++i) {
        for (int j = 0; j < r.Count(); ++j) {
          std::vector<double> w(n, 0.0);
          w[static_cast<size_t>(index[0])] = r.At(i);
          w[static_cast<size_t>(index[1])] = r.At(j);
          add(std::move(w));
        }
      }
      break;
    case SamplerKind::kHalton:
      for (int i = 1; i <= options.count; ++i) {
        std::vector<double> w(n);
        for (size_t d = 0; d < n; ++d) w[d] = r.lo + (r.hi - r.lo) * RadicalInverse(static_cast<unsigned>(i), kPrimes[d]);
        add(std::move(w));
      }
      break;
  }
  return points;
}

}  // namespace gaitspace::experiments
