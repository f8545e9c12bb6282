#include "experiments/weight_sampler.h"

#include <cmath>

#include "gaitspace/base/exact_number.h"

namespace gaitspace::experiments {

namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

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

}  // namespace gaitspace::experiments
