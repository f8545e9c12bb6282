// gaitspace experiment FILE.toml [-o DIR]: run an experiment config (experiments/
// experiment_config.h): fit or read the set, sweep (resumed if DIR holds a partial one), plot,
// export; then DIR/report.md (experiment_report.h) and DIR/experiment.json (each command and
// its exit code). Every step is a gaitspace command line run in this process, printed first.
// Exit 0 done, 2 bad config or a step that failed.
#include <glob.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "commands.h"
#include "experiments/experiment_config.h"
#include "experiments/experiment_report.h"
#include "experiments/results_csv.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/bvh_writer.h"

namespace gaitspace::cli {

namespace {

constexpr int kExitSomeImplausible = 1;

struct ExperimentArgs {
  std::string config, out;
};

Expected<std::vector<std::string>> ExpandGlobs(const std::vector<std::string>& patterns, const std::string& source) {
  std::vector<std::string> out;
  for (const std::string& p : patterns) {
    glob_t g = {};
    const int rc = ::glob(p.c_str(), 0, nullptr, &g);
    std::vector<std::string> found(g.gl_pathv, g.gl_pathv + g.gl_pathc);
    ::globfree(&g);
    if (rc != 0 || found.empty()) return Error{source + ": set.clips: '" + p + "' matches no file"};
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

std::string Quoted(const std::vector<std::string>& args) {
  std::string s = "gaitspace";
  for (const std::string& a : args) s += " " + (a.find_first_of(" *?") == std::string::npos ? a : "'" + a + "'");
  return s;
}

class StepRunner {
 public:
  // Runs a step; false (and the error printed) if it failed.
  bool Run(const experiments::ExperimentStep& step) {
    const std::string line = Quoted(step.args);
    std::printf("$ %s\n", line.c_str());
    std::fflush(stdout);
    const int rc = RunCommandLine(step.args);
    log_.push_back({{"step", step.what}, {"command", line}, {"exit", rc}});
    commands_.push_back(line);
    if (rc == kExitOk || (step.may_fail && rc == kExitSomeImplausible)) return true;
    std::fprintf(stderr, "gaitspace: experiment: step '%s' failed (exit %d)\n", step.what.c_str(), rc);
    return false;
  }
  const nlohmann::json& log() const { return log_; }
  const std::vector<std::string>& commands() const { return commands_; }

 private:
  nlohmann::json log_ = nlohmann::json::array();
  std::vector<std::string> commands_;
};

int RunExperiment(const ExperimentArgs& a) {
  Expected<experiments::ExperimentConfig> c = experiments::ReadExperimentConfig(a.config);
  if (!c) return Fail(c.error());
  const std::string out = a.out.empty() ? "out/experiments/" + c->name : a.out;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return Fail(out + ": cannot create: " + ec.message());
  std::vector<std::string> clips;
  if (!c->clip_globs.empty()) {
    Expected<std::vector<std::string>> found = ExpandGlobs(c->clip_globs, a.config);
    if (!found) return Fail(found.error());
    clips = std::move(found).value();
  }
  StepRunner runner;
  for (const experiments::ExperimentStep& s : experiments::SetUpSteps(*c, clips, out)) {
    if (!runner.Run(s)) return kExitBadInput;
  }
  const std::string set_path = experiments::ExperimentSetPath(*c, out);
  Expected<gait::GaitSet> set = gait::ReadGaitSet(set_path);
  if (!set) return Fail(set.error());
  std::vector<std::string> names;
  for (const gait::GaitModel& g : set->gaits) names.push_back(g.name);
  const std::string csv_path = experiments::ExperimentCsvPath(out);
  const bool resume = std::filesystem::exists(csv_path);
  for (const experiments::ExperimentStep& s : experiments::SweepSteps(*c, names, out, resume)) {
    if (!runner.Run(s)) return kExitBadInput;
  }
  Expected<experiments::ResultsCsvContents> csv = experiments::ReadResultsCsv(csv_path);
  if (!csv) return Fail(csv.error());
  Expected<std::string> summary = base::ReadTextFile(experiments::ExperimentSummaryPath(out), 1 << 26);
  if (!summary) return Fail(summary.error());
  Expected<std::string> report = experiments::ExperimentReport(*c, *summary, *csv, runner.commands());
  if (!report) return Fail(experiments::ExperimentSummaryPath(out) + ": " + report.error());
  const std::string report_path = (std::filesystem::path(out) / "report.md").string();
  if (Status st = base::WriteTextFile(report_path, *report); !st) return Fail(st.error());
  const nlohmann::json log = {{"config", a.config}, {"name", c->name}, {"steps", runner.log()}};
  if (Status st = base::WriteTextFile((std::filesystem::path(out) / "experiment.json").string(), log.dump(2) + "\n"); !st) {
    return Fail(st.error());
  }
  std::printf("%s", report->c_str());
  std::printf("experiment %s: done, report in %s\n", c->name.c_str(), report_path.c_str());
  return kExitOk;
}

}  // namespace

void RegisterExperiment(CLI::App& app, Runner* run) {
  auto a = std::make_shared<ExperimentArgs>();
  CLI::App* sub = app.add_subcommand("experiment", "Run an experiment config: set, sweep, plots, export, report");
  sub->add_option("config", a->config, "Experiment TOML (experiments/*.toml)")->required();
  sub->add_option("-o,--output", a->out, "Output folder (default out/experiments/NAME)");
  sub->callback([a, run] { *run = [a] { return RunExperiment(*a); }; });
}

}  // namespace gaitspace::cli
