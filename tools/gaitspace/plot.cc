// gaitspace plot OUT.csv --metric NAME [-o FILE.svg|.png]: a sweep's results as a heat map
// (2-D grid) or a curve (1-D line or direction), with the plausible boundary or the limits
// marked (experiments/plot_results.h). Exit 0 written, 2 bad input.
#include <cstdio>
#include <memory>

#include "cli_util.h"
#include "commands.h"
#include "experiments/plot_results.h"
#include "experiments/results_csv.h"

namespace gaitspace::cli {

namespace {

struct PlotArgs {
  std::string csv, out;
  experiments::PlotRequest request;
  // The argument of each plottable weight shape's flag, by kind; empty when not given.
  std::vector<std::pair<const experiments::WeightShapeKind*, std::string>> shapes;
};

int RunPlot(PlotArgs a) {
  Expected<experiments::ResultsCsvContents> csv = experiments::ReadResultsCsv(a.csv);
  if (!csv) return Fail(csv.error());
  a.request.source = a.csv;
  for (const auto& [kind, text] : a.shapes) {
    if (text.empty()) continue;
    if (a.request.shape) return Fail("plot: give at most one of " + experiments::WeightShapeFlags(true));
    Expected<experiments::WeightShape> shape = experiments::WeightShape::Parse(*kind, text);
    if (!shape) return Fail(shape.error());
    a.request.shape = std::move(shape).value();
  }
  Expected<experiments::PlotOutcome> plot = experiments::PlotResults(*csv, a.request);
  if (!plot) return Fail(plot.error());
  const std::string out = a.out.empty() ? a.csv + "." + a.request.metric + ".svg" : a.out;
  if (Status st = plot->canvas.Write(out); !st) return Fail(st.error());
  std::printf("%s: %s\n", out.c_str(), plot->description.c_str());
  return kExitOk;
}

}  // namespace

void RegisterPlot(CLI::App& app, Runner* run) {
  auto a = std::make_shared<PlotArgs>();
  CLI::App* sub = app.add_subcommand("plot", "Plot a sweep's CSV: heat map over a grid, or a curve along a line");
  sub->add_option("csv", a->csv, "Results CSV of `gaitspace sweep`")->required();
  sub->add_option("--metric", a->request.metric, "Metric to show (see `check --print-thresholds`)")->required();
  sub->add_option("-o,--output", a->out, "FILE.svg or FILE.png (default: CSV.METRIC.svg)");
  for (const experiments::WeightShapeKind& kind : experiments::AllWeightShapes()) {
    if (!kind.plot_help.empty()) a->shapes.emplace_back(&kind, "");
  }
  for (auto& [kind, text] : a->shapes) sub->add_option("--" + std::string(kind->name), text, std::string(kind->plot_help));
  sub->callback([a, run] { *run = [a] { return RunPlot(*a); }; });
}

}  // namespace gaitspace::cli
