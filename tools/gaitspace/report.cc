// gaitspace report OUT.csv [SET.json] -o report.html: one self-contained HTML page of a sweep
// (experiments/html_report.h), with thumbnails of selected blends rendered headless
// (render_job.h) when the set is given. Exit 0 written, 2 bad input.
#include <stdlib.h>  // mkdtemp

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>

#include "cli_util.h"
#include "commands.h"
#include "experiments/html_report.h"
#include "experiments/results_csv.h"
#include "experiments/sweep_metadata.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/motion/bvh_writer.h"
#include "gaitspace/render/render_job.h"

namespace gaitspace::cli {

namespace {

namespace fs = std::filesystem;

struct ReportArgs {
  std::string csv, set, out, metric, size = "240x320";
  int thumbnails = 8;
  double at_s = 1.0;
  bool quiet = false;
};

Expected<std::string> ReadBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Error{path + ": cannot read"};
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// A private folder for the thumbnails' PNGs, removed with this object.
class TempDir {
 public:
  TempDir() {
    std::string t = (fs::temp_directory_path() / "gaitspace-report-XXXXXX").string();
    if (mkdtemp(t.data())) path_ = t;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Renders each selected row of the set; a thumbnail that fails carries its one-line reason.
std::vector<experiments::ReportThumbnail> RenderThumbnails(const ReportArgs& a, const std::vector<const experiments::PointResult*>& rows,
                                                           int width, int height, std::string* note) {
  std::vector<experiments::ReportThumbnail> out;
  TempDir dir;
  if (dir.path().empty()) {
    *note = "no thumbnails: cannot make a temporary folder";
    return out;
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!a.quiet) std::fprintf(stderr, "gaitspace: report: thumbnail %zu/%zu: %s\n", i + 1, rows.size(), rows[i]->key.c_str());
    render::RenderOptions o;
    o.input = a.set;
    o.weights = rows[i]->key;
    o.output = dir.path() + "/" + std::to_string(i) + ".png";
    o.width = width;
    o.height = height;
    o.at_s = a.at_s;
    o.text = false;
    experiments::ReportThumbnail t;
    t.row = rows[i];
    if (Expected<render::RenderSummary> r = render::RunRender(o); !r) {
      t.note = r.error();
    } else if (Expected<std::string> png = ReadBytes(o.output); !png) {
      t.note = png.error();
    } else {
      t.png.assign(png->begin(), png->end());
    }
    out.push_back(std::move(t));
  }
  return out;
}

int RunReport(const ReportArgs& a) {
  if (a.out.size() < 5 || (a.out.substr(a.out.size() - 5) != ".html" && a.out.substr(a.out.size() - 4) != ".htm")) {
    return Fail("report: -o must name an .html file, got '" + a.out + "'");
  }
  int width = 0, height = 0;
  if (std::sscanf(a.size.c_str(), "%dx%d", &width, &height) != 2 || width < 16 || height < 16 || width > 4096 ||
      height > 4096) {
    return Fail("report: --size must be WxH (16..4096 each), e.g. 240x320");
  }
  Expected<experiments::ResultsCsvContents> csv = experiments::ReadResultsCsv(a.csv);
  if (!csv) return Fail(csv.error());
  std::optional<gait::GaitSet> set;
  if (!a.set.empty()) {
    Expected<gait::GaitSet> s = gait::ReadGaitSet(a.set);
    if (!s) return Fail(s.error());
    std::vector<std::string> names;
    for (const gait::GaitModel& g : s->gaits) names.push_back(g.name);
    if (names != csv->gait_names) {
      return Fail(a.set + ": its gaits are not the CSV's weight columns (" + a.csv + "): not the set the sweep judged");
    }
    if (const std::string* fp = csv->metadata.Get("set")) {
      Expected<std::string> bytes = ReadBytes(a.set);
      if (!bytes) return Fail(bytes.error());
      if (experiments::Fingerprint(*bytes) != *fp) {
        return Fail(a.set + ": not the set the sweep judged (its fingerprint differs from the one " + a.csv + " records)");
      }
    }
    set = std::move(*s);
  }
  experiments::HtmlReportInput in;
  in.csv_path = a.csv;
  in.csv = &*csv;
  in.set_path = a.set;
  in.set = set ? &*set : nullptr;
  in.metric = a.metric;
  in.command = "gaitspace report " + a.csv + (a.set.empty() ? "" : " " + a.set) + " -o " + a.out;
  if (!a.metric.empty()) in.command += " --metric " + a.metric;
  const std::vector<const experiments::PointResult*> rows = experiments::SelectReportBlends(*csv, a.thumbnails);
  if (!set) {
    in.thumbnails_note = "No thumbnails: they need the gait set (gaitspace report CSV SET.json).";
  } else if (rows.empty()) {
    in.thumbnails_note = a.thumbnails == 0 ? "No thumbnails (--thumbnails 0)." : "No rows to show.";
  } else {
    in.thumbnails = RenderThumbnails(a, rows, width, height, &in.thumbnails_note);
  }
  Expected<std::string> html = experiments::HtmlReport(in);
  if (!html) return Fail(html.error());
  if (Status st = base::WriteTextFile(a.out, *html); !st) return Fail(st.error());
  int rendered = 0;
  for (const experiments::ReportThumbnail& t : in.thumbnails) rendered += !t.png.empty();
  if (!a.quiet) {
    std::printf("%s: %zu points, %d of %zu thumbnails, %zu bytes\n", a.out.c_str(), csv->rows.size(), rendered,
                in.thumbnails.size(), html->size());
  }
  for (const experiments::ReportThumbnail& t : in.thumbnails) {
    if (t.png.empty()) std::fprintf(stderr, "gaitspace: report: %s: not rendered: %s\n", t.row->key.c_str(), t.note.c_str());
  }
  return kExitOk;
}

}  // namespace

void RegisterReport(CLI::App& app, Runner* run) {
  auto a = std::make_shared<ReportArgs>();
  CLI::App* sub = app.add_subcommand("report", "One self-contained HTML page of a sweep: fit, plausibility map, limits, thumbnails");
  sub->add_option("csv", a->csv, "Results CSV of `gaitspace sweep`")->required();
  sub->add_option("set", a->set, "The SET.json the sweep judged (adds the fit section and thumbnails)");
  sub->add_option("-o,--output", a->out, "OUT.html")->required();
  sub->add_option("--metric", a->metric, "Metric of every figure (default: per figure, the one failing most there)");
  sub->add_option("--thumbnails", a->thumbnails, "Blends to render (0: none)")->capture_default_str()->check(CLI::Range(0, 64));
  sub->add_option("--size", a->size, "Thumbnail size WxH")->capture_default_str();
  sub->add_option("--at", a->at_s, "Time of the walk each thumbnail shows, s")->capture_default_str()->check(CLI::Range(0.0, 600.0));
  sub->add_flag("--quiet", a->quiet, "Print nothing on success");
  sub->callback([a, run] { *run = [a] { return RunReport(*a); }; });
}

}  // namespace gaitspace::cli
