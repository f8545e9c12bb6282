#include "experiments/html_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include "gaitspace/base/base64.h"
#include "experiments/experiment_report.h"
#include "gaitspace/base/exact_number.h"
#include "experiments/plot_charts.h"
#include "experiments/report_text.h"
#include "experiments/plausible_region.h"
#include "experiments/plot_results.h"
#include "experiments/sweep_metadata.h"
#include "experiments/sweep_shapes.h"
#include "gaitspace/base/xml_escape.h"
#include "gaitspace/physics/metrics.h"

namespace gaitspace::experiments {

namespace {

constexpr const char* kFallbackMetric = "id_residual_mean_bw";

std::string Esc(const std::string& s) { return base::XmlEscape(s); }

// The metric named most often in the rows' reasons (ties: report order), else the fallback.
std::string MostFailing(const std::vector<const PointResult*>& rows) {
  std::map<std::string, int> count;
  for (const PointResult* r : rows) {
    for (const std::string& m : FailingMetrics(*r)) ++count[m];
  }
  std::string best = kFallbackMetric;
  int most = 0;
  for (const physics::MetricInfo& m : physics::AllMetrics()) {
    const auto it = count.find(std::string(m.name));
    if (it != count.end() && it->second > most) best = it->first, most = it->second;
  }
  return best;
}

const char* kStyle = R"(
body{font-family:sans-serif;max-width:1180px;margin:1.5em auto;padding:0 1em;color:#222}
h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:1.8em}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}
th,td{border:1px solid #ccc;padding:.25em .5em;text-align:right;white-space:nowrap}td.why,th{white-space:normal}th{background:#f2f2f2}
td.l,th.l{text-align:left}.plausible{color:#096b2c}.implausible,.unstable,.error{color:#b42020}
figure{display:inline-block;margin:.5em;vertical-align:top}figure svg{max-width:100%;height:auto}
figure.chart{width:500px}figure.chart svg{width:100%}
figcaption{font-size:.85em;max-width:380px}.thumbs figure{width:240px;margin:.4em}.note{color:#666;font-size:.9em}
code{background:#f4f4f4;padding:0 .2em}
)";

// The blend's non-zero weights ("tired=2"), or "average".
std::string ShortKey(const PointResult& r, const std::vector<std::string>& names) {
  std::vector<std::string> parts;
  for (size_t g = 0; g < r.weights.size() && g < names.size(); ++g) {
    if (r.weights[g] != 0) parts.push_back(names[g] + "=" + base::FormatExact(r.weights[g]));
  }
  return parts.empty() ? "average" : Join(parts, ",");
}

std::string VerdictSpan(const std::string& verdict) {
  return "<span class=\"" + Esc(verdict) + "\">" + Esc(verdict) + "</span>";
}

std::string SweepSection(const HtmlReportInput& in, const physics::ThresholdTable& table) {
  const ResultsCsvContents& csv = *in.csv;
  std::map<std::string, int> verdicts;
  for (const PointResult& r : csv.rows) ++verdicts[std::string(PointVerdictName(r.verdict))];
  std::string s = "<h2 id=\"sweep\">Sweep</h2>\n<p>" + std::to_string(csv.rows.size()) + " points over the weights of " +
                  Esc(Join(csv.gait_names, ", ")) + ":";
  for (const auto& [v, n] : verdicts) {
    s += ' ';  // appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on " " + to_string(n)
    s += std::to_string(n);
    s += ' ';
    s += VerdictSpan(v);
    s += ';';
  }
  if (!csv.rows.empty()) {
    s += " plausible fraction " + FormatNumber("%.3f", static_cast<double>(verdicts["plausible"]) / csv.rows.size()) + ".";
  }
  s += "</p>\n";
  if (csv.dropped_partial_line) s += "<p class=\"note\">The CSV ends in an unfinished line (a sweep stopped mid-write); it was left out.</p>\n";
  if (const std::string* c = csv.metadata.Get("cycles")) s += "<p>Strides judged per point: " + Esc(*c) + ".</p>\n";
  s += "<table><tr><th class=\"l\">metric</th><th>min</th><th>max</th><th class=\"l\">unit</th><th class=\"l\">what</th></tr>\n";
  for (const physics::Threshold& t : table.rows) {
    if (!t.min && !t.max) continue;
    const physics::MetricInfo* m = physics::FindMetric(t.metric);
    s += "<tr><td class=\"l\">" + Esc(t.metric) + "</td><td>" + (t.min ? base::FormatExact(*t.min) : "") + "</td><td>" +
         (t.max ? base::FormatExact(*t.max) : "") + "</td><td class=\"l\">" + (m ? Esc(std::string(m->unit)) : "") +
         "</td><td class=\"l\">" + (m ? Esc(std::string(m->description)) : "") + "</td></tr>\n";
  }
  s += "</table>\n<p class=\"note\">Thresholds " +
       std::string(csv.metadata.Get("thresholds") ? "as recorded in the CSV by the sweep." : "the defaults (the CSV records none).") +
       "</p>\n";
  return s;
}

std::string FitSection(const HtmlReportInput& in) {
  std::string s = "<h2 id=\"fit\">Fit fidelity</h2>\n";
  if (!in.set) return s + "<p class=\"note\">No gait set given: `gaitspace report CSV SET.json` adds each gait's fit.</p>\n";
  const gait::GaitSet& set = *in.set;
  s += "<p>" + Esc(in.set_path) + ": " + std::to_string(set.gaits.size()) + " gaits. Errors compare each model with the " +
       "clips it was fitted to, over their steady segment; skate is foot travel on the floor per metre walked.</p>\n";
  s += "<table><tr><th class=\"l\">gait</th><th>clips</th><th>strides</th><th>period (s)</th><th>speed (m/s)</th>"
       "<th>PCs</th><th>variance explained</th><th>fit R&#178;</th><th>rms angle (deg)</th><th>rms position (mm)</th>"
       "<th>stance foot (mm)</th><th>data skate (m/m)</th><th>model skate (m/m)</th></tr>\n";
  BarChart quality{"How much of each gait the model keeps", "fraction", {}, {{"variance explained", {}}, {"fit R2", {}}}};
  BarChart skate{"Foot skate: data and model", "skate (m/m)", {}, {{"data", {}}, {"model", {}}}};
  for (size_t g = 0; g < set.gaits.size(); ++g) {
    const gait::GaitModel& model = set.gaits[g];
    const std::optional<gait::GaitFitSummary>& f = g < set.fits.size() ? set.fits[g] : std::nullopt;
    s += "<tr><td class=\"l\">" + Esc(model.name) + "</td>";
    quality.categories.push_back(model.name);
    skate.categories.push_back(model.name);
    if (!f) {
      s += "<td colspan=\"12\" class=\"l\">not known (the set does not record this gait's fit)</td></tr>\n";
      for (BarSeries* b : {&quality.series[0], &quality.series[1], &skate.series[0], &skate.series[1]}) b->values.push_back(std::nullopt);
      continue;
    }
    s += "<td>" + std::to_string(f->num_clips) + "</td><td>" + std::to_string(f->num_cycles) + "</td><td>" +
         FormatNumber("%.3f", f->period_s) + "</td><td>" + FormatNumber("%.3f", f->speed_mps) + "</td><td>" +
         std::to_string(model.components.size()) + "</td><td>" + FormatNumber("%.3f", f->variance_explained) + "</td><td>" +
         FormatNumber("%.3f", f->fit_r2) + "</td><td>" + FormatNumber("%.2f", f->rms_angle_error_deg) + "</td><td>" +
         FormatNumber("%.0f", 1000 * f->rms_position_error_m) + "</td><td>" + FormatNumber("%.0f", 1000 * f->stance_foot_error_m) +
         "</td><td>" + FormatNumber("%.3f", f->data_skate_m_per_m) + "</td><td>" + FormatNumber("%.3f", f->model_skate_m_per_m) + "</td></tr>\n";
    quality.series[0].values.push_back(f->variance_explained);
    quality.series[1].values.push_back(f->fit_r2);
    skate.series[0].values.push_back(f->data_skate_m_per_m);
    skate.series[1].values.push_back(f->model_skate_m_per_m);
  }
  s += "</table>\n<figure>" + DrawBars(quality).ToSvg() + "<figcaption>Variance of the posture space kept by the " +
       "principal components, and R&#178; of the sines on the components' coefficients.</figcaption></figure>\n";
  s += "<figure>" + DrawBars(skate).ToSvg() + "<figcaption>Skate of the clips and of their models (each by its own " +
       "foot contacts): what the physics check has to clean up.</figcaption></figure>\n";
  return s;
}

Expected<std::string> Figure(const ResultsCsvContents& csv, const HtmlReportInput& in, const WeightShape& shape,
                             const std::vector<const PointResult*>& rows, const std::string& caption) {
  PlotRequest request;
  request.shape = shape;
  request.metric = in.metric.empty() ? MostFailing(rows) : in.metric;
  request.source = in.csv_path;
  Expected<PlotOutcome> plot = PlotResults(csv, request);
  if (!plot) return std::move(plot).take_error();
  return "<figure class=\"chart\">" + plot->canvas.ToSvg() + "<figcaption>" + caption + " Metric: <code>" + Esc(request.metric) +
         "</code>" + (in.metric.empty() ? " (named most often in the reasons there)" : "") + ".</figcaption></figure>\n";
}

std::string LimitCell(const WayLimit& w) {
  if (w.status == WayStatus::kLimit) return base::FormatExact(w.last_plausible_t);
  if (w.status == WayStatus::kPlausibleThroughout) return "&ge; " + base::FormatExact(w.last_plausible_t);
  return "";
}

}  // namespace

std::vector<const PointResult*> SelectReportBlends(const ResultsCsvContents& csv, int count) {
  std::vector<const PointResult*> out;
  std::set<const PointResult*> taken;
  auto add = [&](const PointResult* r) {
    if (r && static_cast<int>(out.size()) < count && taken.insert(r).second) out.push_back(r);
  };
  for (const PointResult& r : csv.rows) {
    if (std::all_of(r.weights.begin(), r.weights.end(), [](double w) { return w == 0; })) {
      add(&r);
      break;
    }
  }
  for (const SweepLine& line : FindSweepShapes(csv).lines) {
    for (const WayLimit* w : {&line.up, &line.down}) {
      if (w->status != WayStatus::kLimit) continue;
      add(w->last_plausible);
      add(w->first_implausible);
    }
  }
  auto norm = [](const PointResult* r) {
    double s = 0;
    for (double w : r->weights) s += w * w;
    return s;
  };
  std::vector<const PointResult*> plausible, implausible;
  for (const PointResult& r : csv.rows) (r.plausible() ? plausible : implausible).push_back(&r);
  std::stable_sort(plausible.begin(), plausible.end(), [&](auto* p, auto* q) { return norm(p) > norm(q); });
  std::stable_sort(implausible.begin(), implausible.end(), [&](auto* p, auto* q) { return norm(p) < norm(q); });
  for (size_t i = 0; i < std::max(plausible.size(), implausible.size()); ++i) {
    if (i < plausible.size()) add(plausible[i]);
    if (i < implausible.size()) add(implausible[i]);
  }
  return out;
}

Expected<std::string> HtmlReport(const HtmlReportInput& in) {
  if (!in.csv) return Error{"report: no results CSV"};
  if (!in.metric.empty() && !physics::FindMetric(in.metric)) return Error{"--metric: unknown metric '" + in.metric + "'"};
  const ResultsCsvContents& csv = *in.csv;
  Expected<physics::ThresholdTable> table = MetadataThresholds(csv.metadata);
  if (!table) return Error{in.csv_path + ":1: " + table.error()};

  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>gaitspace report: " +
                  Esc(in.csv_path) + "</title>\n<style>" + kStyle + "</style></head><body>\n";
  h += "<h1>gaitspace report: " + Esc(in.csv_path) + "</h1>\n";
  h += "<p><a href=\"#sweep\">sweep</a> &middot; <a href=\"#fit\">fit fidelity</a> &middot; <a href=\"#map\">"
       "plausibility</a> &middot; <a href=\"#limits\">limits</a> &middot; <a href=\"#blends\">blends</a></p>\n";
  if (!in.command.empty()) h += "<p class=\"note\">Made by <code>" + Esc(in.command) + "</code>.</p>\n";
  h += SweepSection(in, *table);
  h += FitSection(in);

  const SweepShapes shapes = FindSweepShapes(csv);
  h += "<h2 id=\"map\">Plausibility</h2>\n";
  if (shapes.lines.empty() && shapes.grids.empty()) {
    h += "<p class=\"note\">The points lie on no line or grid of weights (e.g. scattered samples): no map to draw.</p>\n";
  }
  for (const SweepGrid& g : shapes.grids) {
    std::vector<const PointResult*> rows;
    for (const PointResult& r : csv.rows) {
      bool on = true;
      for (size_t k = 0; k < r.weights.size(); ++k) on = on && (static_cast<int>(k) == g.a || static_cast<int>(k) == g.b || r.weights[k] == 0);
      if (on) rows.push_back(&r);
    }
    std::string caption = "Grid " + Esc(g.name) + ", " + std::to_string(g.points) + " points.";
    if (Expected<RegionReport> region = AnalyseGridRegion(csv, g.a, g.b)) {
      caption += " " + std::to_string(region->plausible) + " plausible in " + std::to_string(region->regions) +
                 (region->regions == 1 ? " connected region" : " connected regions") + "; the inputs' hull (average, " +
                 Esc(csv.gait_names[g.a]) + ", " + Esc(csv.gait_names[g.b]) + "): " +
                 std::to_string(region->triangle.plausible) + " of " + std::to_string(region->triangle.points) +
                 " grid points plausible" + (region->triangle.in_one_region ? ", all in one region." : ".");
    }
    Expected<std::string> fig = Figure(csv, in, g.shape, rows, caption);
    if (!fig) return std::move(fig).take_error();
    h += *fig;
  }
  for (const SweepLine& l : shapes.lines) {
    Expected<std::string> fig = Figure(csv, in, l.shape, l.rows, "Along " + Esc(l.name) + ", " + std::to_string(l.t.size()) + " points.");
    if (!fig) return std::move(fig).take_error();
    h += *fig;
  }

  h += "<h2 id=\"limits\">Limits</h2>\n";
  if (shapes.lines.empty()) {
    h += "<p class=\"note\">No line of weights: no limits.</p>\n";
  } else {
    h += "<p>Walking out from each line's origin (t = 0: the average for a direction, the first gait for a line), "
         "the last plausible t before the first implausible one; the boundary lies between the two.</p>\n";
    h += "<table><tr><th class=\"l\">line</th><th class=\"l\">way</th><th class=\"l\">status</th><th>limit t</th>"
         "<th>first implausible t</th><th>points</th><th class=\"l\">reasons there</th></tr>\n";
    for (const SweepLine& l : shapes.lines) {
      for (const auto& [way, w] : {std::pair<const char*, const WayLimit*>{"t &gt; 0", &l.up}, {"t &lt; 0", &l.down}}) {
        if (w->status == WayStatus::kNoPoints) continue;
        h += "<tr><td class=\"l\">" + Esc(l.name) + "</td><td class=\"l\">" + way + "</td><td class=\"l\">" +
             WayStatusName(w->status) + "</td><td>" + LimitCell(*w) + "</td><td>" +
             (w->first_implausible ? base::FormatExact(w->first_implausible_t) : "") + "</td><td>" + std::to_string(w->points) +
             "</td><td class=\"l why\">";
        const PointResult* why = w->first_implausible ? w->first_implausible
                                 : w->status == WayStatus::kImplausibleAtOrigin ? l.origin
                                                                                : nullptr;
        if (why) h += Esc(Join(why->reasons, "; "));
        if (w->status == WayStatus::kImplausibleAtOrigin && !l.origin) h += "origin not measured";
        h += "</td></tr>\n";
      }
    }
    h += "</table>\n";
  }

  h += "<h2 id=\"blends\">Blends</h2>\n";
  if (in.thumbnails.empty()) {
    h += "<p class=\"note\">" + Esc(in.thumbnails_note.empty() ? "No thumbnails." : in.thumbnails_note) + "</p>\n";
  } else {
    h += "<p>The walk of selected blends (the average, the last plausible and first implausible point of each limit, "
         "then the farthest plausible and nearest implausible points), as the check judges it: feet cleaned.</p>\n"
         "<div class=\"thumbs\">\n";
    for (const ReportThumbnail& t : in.thumbnails) {
      if (!t.row) continue;
      h += "<figure>";
      if (!t.png.empty()) {
        h += "<img alt=\"" + Esc(ShortKey(*t.row, csv.gait_names)) + "\" src=\"data:image/png;base64," + base::Base64Encode(t.png) + "\">";
      } else {
        h += "<p class=\"note\">" + Esc(t.note.empty() ? "not rendered" : t.note) + "</p>";
      }
      h += "<figcaption><code>" + Esc(ShortKey(*t.row, csv.gait_names)) + "</code>: " + VerdictSpan(std::string(PointVerdictName(t.row->verdict)));
      if (!t.row->reasons.empty()) h += " &mdash; " + Esc(t.row->reasons.front());
      h += "</figcaption></figure>\n";
    }
    h += "</div>\n";
  }
  h += "</body></html>\n";
  return h;
}

}  // namespace gaitspace::experiments
