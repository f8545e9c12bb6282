#include "experiments/sweep_summary.h"

#include <nlohmann/json.hpp>

#include "gaitspace/motion/bvh_writer.h"

namespace gaitspace::experiments {

namespace {

nlohmann::json Weights(const std::vector<std::string>& names, const std::vector<double>& w) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t i = 0; i < names.size() && i < w.size(); ++i) j[names[i]] = w[i];
  return j;
}

}  // namespace

std::string SummaryToJson(const SweepSummary& s) {
  const SweepCounts& c = s.counts;
  nlohmann::json j = {{"set", s.set_path},
                      {"csv", s.csv_path},
                      {"mode", s.mode},
                      {"gaits", s.gaits},
                      {"jobs", s.jobs},
                      {"points", c.points},
                      {"rollouts", c.rollouts},
                      {"resumed", c.resumed},
                      {"plausible", c.plausible},
                      {"implausible", c.implausible},
                      {"unstable", c.unstable},
                      {"errors", c.errors},
                      {"plausible_fraction", c.points > 0 ? static_cast<double>(c.plausible) / c.points : 0.0},
                      {"wall_time_s", s.wall_time_s},
                      {"stopped", s.stopped}};
  if (s.mode == "limits") {
    nlohmann::json rays = nlohmann::json::array();
    for (size_t r = 0; r < s.rays.size() && r < s.limits.rays.size(); ++r) {
      const Ray& ray = s.rays[r];
      const RayLimit& l = s.limits.rays[r];
      nlohmann::json samples = nlohmann::json::array();
      for (size_t k = 0; k < l.t.size(); ++k) samples.push_back({{"t", l.t[k]}, {"plausible", static_cast<bool>(l.plausible[k])}});
      const bool found = l.kind == LimitKind::kFound;
      rays.push_back({{"ray", ray.name},
                      {"origin", Weights(s.gaits, ray.origin)},
                      {"direction", Weights(s.gaits, ray.direction)},
                      {"status", LimitKindName(l.kind)},
                      {"limit", found ? nlohmann::json(l.last_plausible_t) : nlohmann::json()},
                      {"bracket", found ? nlohmann::json({l.last_plausible_t, l.first_implausible_t}) : nlohmann::json()},
                      {"limit_weights", found ? Weights(s.gaits, ray.At(l.last_plausible_t)) : nlohmann::json()},
                      {"samples", samples}});
    }
    j["limits"] = rays;
    j["limit_search"] = {{"max_weight", s.limit_options.max_t},
                         {"bracket_step", s.limit_options.bracket_step},
                         {"tolerance", s.limit_options.tolerance},
                         {"evaluations", s.limits.evaluations}};
  }
  return j.dump(2) + "\n";
}

Status WriteSummary(const std::string& path, const SweepSummary& summary) {
  return base::WriteTextFile(path, SummaryToJson(summary));
}

}  // namespace gaitspace::experiments
