#include "gaitspace/gait/gait_blend.h"

#include <charconv>
#include <cmath>

namespace gaitspace::gait {

Expected<std::vector<GaitWeight>> ParseWeights(std::string_view text) {
  std::vector<GaitWeight> out;
  while (!text.empty()) {
    const size_t comma = text.find(',');
    const std::string_view item = text.substr(0, comma);
    text = comma == std::string_view::npos ? std::string_view() : text.substr(comma + 1);
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      return Error{"--weights: '" + std::string(item) + "' is not NAME=WEIGHT"};
    }
    GaitWeight w;
    w.name = std::string(item.substr(0, eq));
    std::string_view number = item.substr(eq + 1);
    if (!number.empty() && number.front() == '+') number.remove_prefix(1);
    auto [ptr, ec] = std::from_chars(number.data(), number.data() + number.size(), w.weight);
    if (ec != std::errc() || ptr != number.data() + number.size() || !std::isfinite(w.weight)) {
      return Error{"--weights: weight '" + std::string(item.substr(eq + 1)) + "' of '" + w.name + "' is not a number"};
    }
    out.push_back(std::move(w));
  }
  if (out.empty()) return Error{"--weights: no NAME=WEIGHT given"};
  return out;
}

Expected<PostureSeries> BlendGaits(const GaitSet& set, const std::vector<double>& weights) {
  const size_t n = set.gaits.size();
  if (n == 0) return Error{"the gait set is empty"};
  if (weights.size() != n) return Error{"expected one weight per gait"};
  int harmonics = 0;
  for (const GaitModel& g : set.gaits) {
    for (const GaitComponent& c : g.components) {
      for (int h : c.harmonics) harmonics = std::max(harmonics, h);
    }
  }
  // Coefficient of gait i: w_i + (1 - sum w) / n.
  double sum = 0.0;
  for (double w : weights) sum += w;
  const double avg_share = (1.0 - sum) / static_cast<double>(n);
  PostureSeries out;
  for (size_t i = 0; i < n; ++i) {
    const PostureSeries s = set.gaits[i].Series().WithHarmonics(harmonics);
    const double c = weights[i] + avg_share;
    if (i == 0) {
      out = s;
      out.constant *= c;
      out.sine *= c;
      out.cosine *= c;
      out.frequency_hz *= c;
      out.speed_mps *= c;
    } else {
      out.constant += c * s.constant;
      out.sine += c * s.sine;
      out.cosine += c * s.cosine;
      out.frequency_hz += c * s.frequency_hz;
      out.speed_mps += c * s.speed_mps;
    }
  }
  if (!(out.frequency_hz > 0.0 && out.frequency_hz <= kMaxStrideFrequencyHz)) {
    return Error{"the blend's stride frequency is " + std::to_string(out.frequency_hz) + " Hz: not a walk (a gait's is in (0, " +
                 std::to_string(static_cast<int>(kMaxStrideFrequencyHz)) + "] Hz; the weights reach too far outside the set)"};
  }
  return out;
}

Expected<std::vector<double>> WeightsInSetOrder(const GaitSet& set, const std::vector<GaitWeight>& weights) {
  std::vector<double> w(set.gaits.size(), 0.0);
  std::vector<bool> seen(set.gaits.size(), false);
  for (const GaitWeight& gw : weights) {
    const int i = set.Find(gw.name);
    if (i < 0) {
      std::string names;
      for (const GaitModel& g : set.gaits) names += (names.empty() ? "" : ", ") + g.name;
      return Error{"unknown gait '" + gw.name + "' (the set has: " + names + ")"};
    }
    if (seen[static_cast<size_t>(i)]) return Error{"gait '" + gw.name + "' is weighted twice"};
    seen[static_cast<size_t>(i)] = true;
    w[static_cast<size_t>(i)] = gw.weight;
  }
  return w;
}

Expected<PostureSeries> BlendGaits(const GaitSet& set, const std::vector<GaitWeight>& weights) {
  Expected<std::vector<double>> w = WeightsInSetOrder(set, weights);
  if (!w) return std::move(w).take_error();
  return BlendGaits(set, *w);
}

}  // namespace gaitspace::gait
