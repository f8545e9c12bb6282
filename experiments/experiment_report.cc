#include "experiments/experiment_report.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

#include "experiments/limit_search.h"
#include "experiments/plausible_region.h"
#include "experiments/report_text.h"
#include "experiments/weight_sampler.h"
#include "experiments/weight_shape.h"

namespace gaitspace::experiments {

namespace {

int Index(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

std::string LimitTable(const ExperimentConfig& c, const nlohmann::json& summary, const ResultsCsvContents& csv) {
  std::map<std::string, const PointResult*> by_key;
  for (const PointResult& r : csv.rows) by_key.emplace(r.key, &r);
  const int origin = c.origin == "average" ? -1 : Index(csv.gait_names, c.origin);
  const std::vector<Ray> rays = LimitRays(csv.gait_names, origin);
  std::string s = "| ray | status | limit (last plausible t) | first implausible t | ended by | points |\n";
  s += "|---|---|---|---|---|---|\n";
  const nlohmann::json& limits = summary.at("limits");
  for (size_t r = 0; r < limits.size() && r < rays.size(); ++r) {
    const nlohmann::json& l = limits[r];
    std::string ended = "-", lo = "-", hi = "-";
    if (l.at("bracket").is_array()) {
      lo = FormatNumber("%.4g", l["bracket"][0].get<double>());
      const double t_hi = l["bracket"][1].get<double>();
      hi = FormatNumber("%.4g", t_hi);
      const auto it = by_key.find(PointKey(csv.gait_names, rays[r].At(t_hi)));
      if (it != by_key.end()) ended = Join(FailingMetrics(*it->second), ", ");
    }
    s += "| " + l.at("ray").get<std::string>() + " | " + l.at("status").get<std::string>() + " | " + lo + " | " + hi +
         " | " + ended + " | " + std::to_string(l.at("samples").size()) + " |\n";
  }
  const nlohmann::json& ls = summary.at("limit_search");
  const double tol = ls.at("tolerance").get<double>(), max_t = ls.at("max_weight").get<double>();
  const int grid_per_ray = static_cast<int>(max_t / tol + 1e-9) + 1;
  const int evaluations = ls.at("evaluations").get<int>();
  s += "\nRollouts: " + std::to_string(evaluations) + " distinct points for " + std::to_string(rays.size()) +
       " rays; a " + FormatNumber("%g", tol) + "-step grid over 0.." + FormatNumber("%g", max_t) + " on every ray would need " +
       std::to_string(grid_per_ray) + " per ray, " + std::to_string(static_cast<int>(rays.size()) * (grid_per_ray - 1) + 1) +
       " in all (the origin shared): " + FormatNumber("%.1f", (static_cast<double>(rays.size()) * (grid_per_ray - 1) + 1) / evaluations) +
       "x more.\n";
  return s;
}

std::string RegionText(const ExperimentConfig& c, const ResultsCsvContents& csv) {
  const int a = Index(csv.gait_names, c.gaits[0]), b = Index(csv.gait_names, c.gaits[1]);
  Expected<RegionReport> r = AnalyseGridRegion(csv, a, b);
  if (!r) return "Region analysis: " + r.error() + "\n";
  std::vector<std::string> sizes;
  for (int n : r->region_sizes) sizes.push_back(std::to_string(n));
  auto hull = [](const HullCheck& h) {
    return std::to_string(h.plausible) + " of " + std::to_string(h.points) + " grid points plausible, " +
           (h.in_one_region ? "all in one region" : "not all in one region");
  };
  return "Plausible cells: " + std::to_string(r->plausible) + " of " + std::to_string(r->cells) + " in " +
         std::to_string(r->regions) + " 4-connected region(s) (sizes " + Join(sizes, ", ") + ").\n\n" +
         "- hull of the inputs in the plane (segment " + c.gaits[0] + " (1,0) - " + c.gaits[1] + " (0,1)): " +
         hull(r->segment) + "\n- triangle average (0,0), " + c.gaits[0] + ", " + c.gaits[1] + ": " + hull(r->triangle) +
         "\n";
}

}  // namespace

std::vector<std::string> FailingMetrics(const PointResult& row) {
  std::vector<std::string> out;
  for (const std::string& reason : row.reasons) {
    const std::string name = reason.substr(0, reason.find(' '));
    if (!name.empty() && std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  }
  return out;
}

Expected<std::string> ExperimentReport(const ExperimentConfig& c, const std::string& summary_json,
                                       const ResultsCsvContents& csv, const std::vector<std::string>& commands) {
  nlohmann::json s;
  try {
    s = nlohmann::json::parse(summary_json);
    std::string md = "# Experiment " + c.name + "\n\n" + (c.description.empty() ? "" : c.description + "\n\n");
    md += "Commands:\n\n```sh\n" + Join(commands, "\n") + "\n```\n\n";
    md += "Points: " + std::to_string(s.at("points").get<int>()) + " (" + std::to_string(s.at("rollouts").get<int>()) +
          " rollouts in this run, " + std::to_string(s.at("resumed").get<int>()) + " resumed); plausible " +
          std::to_string(s.at("plausible").get<int>()) + " (fraction " + FormatNumber("%.3f", s.at("plausible_fraction").get<double>()) +
          "), implausible " + std::to_string(s.at("implausible").get<int>()) + ", unstable " +
          std::to_string(s.at("unstable").get<int>()) + ", errors " + std::to_string(s.at("errors").get<int>()) + "; " +
          FormatNumber("%.1f", s.at("wall_time_s").get<double>()) + " s on " + std::to_string(s.at("jobs").get<int>()) + " jobs.\n\n";
    if (c.mode == "limits") md += LimitTable(c, s, csv);
    if (const WeightShapeKind* kind = FindWeightShape(c.mode); kind && kind->dims == 2) md += RegionText(c, csv);
    return md;
  } catch (const nlohmann::json::exception& e) {
    return Error{"summary: " + std::string(e.what())};
  }
}

}  // namespace gaitspace::experiments
