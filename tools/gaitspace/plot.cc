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
};

int RunPlot(PlotArgs a) {
  Expected<experiments::ResultsCsvContents> csv = experiments::ReadResultsCsv(a.csv);
  if (!csv) return Fail(csv.error());
  a.request.source = a.csv;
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
  sub->add_option("--line", a->request.line, "A:B: plot the rows on the line from A to B");
  sub->add_option("--direction", a->request.direction, "G: plot the rows along G's direction from the average");
  sub->add_option("--grid", a->request.grid, "A,B: plot the rows of the grid over A and B");
  sub->callback([a, run] { *run = [a] { return RunPlot(*a); }; });
}

}  // namespace gaitspace::cli
