// The HTML report of a sweep (`gaitspace report OUT.csv [SET.json] -o report.html`, issue 6):
// one self-contained file, no network and no script: CSS inline, figures as inline SVG
// (PlotCanvas), thumbnails as PNG data: URLs. Sections:
//
//   sweep      rows and verdicts, the thresholds recorded in the CSV's metadata;
//   fit        per gait of the set (if given and fitted): the fit summary's fidelity figures
//              (gait_fit.h) as a table and two bar charts;
//   map        a heat map per grid and a curve per line the rows lie on (sweep_shapes.h), each
//              of the metric named most often in the reasons of its rows (or a chosen one);
//   limits     per line and way from its origin: the limit, the first implausible t and the
//              reasons there;
//   blends     the thumbnails given (SelectReportBlends picks the rows), verdict and reason.
//
// Every number comes from the CSV or the set; the output is a function of the inputs alone.
#pragma once

#include <string>
#include <vector>

#include "experiments/results_csv.h"
#include "gaitspace/base/expected.h"
#include "gaitspace/gait/gait_set.h"

namespace gaitspace::experiments {

struct ReportThumbnail {
  const PointResult* row = nullptr;  // the blend shown (a row of the CSV)
  std::vector<unsigned char> png;    // the encoded PNG; empty: not rendered (note says why)
  std::string note;
};

struct HtmlReportInput {
  std::string csv_path;
  const ResultsCsvContents* csv = nullptr;  // required
  std::string set_path;
  const gait::GaitSet* set = nullptr;       // optional: the fit section needs it
  std::string metric;                       // one of physics::AllMetrics() for every figure; empty: per figure
  std::vector<ReportThumbnail> thumbnails;
  std::string thumbnails_note;              // shown when there are no thumbnails (why)
  std::string command;                      // the command line that made the report
};

// Errors: no CSV, an unknown metric, thresholds in the metadata that do not parse.
Expected<std::string> HtmlReport(const HtmlReportInput& input);

// The rows worth a thumbnail, at most `count`, in this order: the average (all weights 0) if
// measured; per line of the sweep (sweep_shapes.h) and way with a limit, its last plausible and
// first implausible row; then the plausible rows farthest from the average and the implausible
// ones nearest to it, alternately (ties by id). Pointers into `csv`.
std::vector<const PointResult*> SelectReportBlends(const ResultsCsvContents& csv, int count);

}  // namespace gaitspace::experiments
