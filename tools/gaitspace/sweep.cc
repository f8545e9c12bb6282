// gaitspace sweep SET.json (--line A:B | --direction G | --grid A,B | --samples N: a weight shape,
// experiments/weight_shape.h | --limits | --presets P.toml [--junit OUT.xml]) -o OUT.csv
// [--shard i/N]: judge many blends of a gait set in parallel (experiments/sweep.h), one CSV row per
// finished point, flushed; --resume continues a killed run; Ctrl-C stops cleanly (exit 130).
// Exit 0 every point plausible (--limits: every ray found its limit or stayed plausible),
// 1 some implausible or failed, 2 bad input.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>

#include "cli_util.h"
#include "commands.h"
#include "mpi_ranks.h"
#include "experiments/limit_search.h"
#include "experiments/presets.h"
#include "experiments/results_merge.h"
#include "experiments/sweep.h"
#include "experiments/sweep_summary.h"
#include "experiments/weight_sampler.h"
#include "experiments/weight_shape.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/motion/bvh_writer.h"
#include "judge_flags.h"

namespace gaitspace::cli {

namespace {

constexpr int kExitSomeFailed = 1;
constexpr int kExitInterrupted = 130;  // 128 + SIGINT, the shell's convention

// Set by SIGINT / SIGTERM; read by the sweep's workers before they take a new point. A
// lock-free atomic is async-signal-safe; this is the one global the signal handler needs.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void OnSignal(int) {
  if (g_stop.exchange(true)) {
    // A second signal abandons the points in flight: every finished one is on disk already.
    constexpr char kMessage[] = "gaitspace: sweep abandoned (second signal); --resume continues it\n";
    (void)!::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    ::_exit(kExitInterrupted);
  }
}

void InstallSignalHandlers() {
  struct sigaction sa = {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A file-size limit (ulimit -f) then fails the write with EFBIG, reported like a full disk,
  // instead of killing the sweep.
  std::signal(SIGXFSZ, SIG_IGN);
}

struct SweepArgs {
  std::string set;
  // The argument of each weight shape's flag (experiments::AllWeightShapes() order), empty when
  // not given.
  std::vector<std::string> shapes = std::vector<std::string>(experiments::AllWeightShapes().size());
  bool limits = false;
  std::string origin = "average";
  std::string range;
  double step = 0;
  double max_weight = 3.0;
  double tolerance = 0.05;
  std::string out_csv, summary;
  std::string presets, junit;
  std::string shard;  // "i/N"
  int jobs = 0;
  JudgeFlags judge;
  bool resume = false, quiet = false;
};

// A one-line bar with ETA on stderr, redrawn after each point (stderr a TTY, not --quiet).
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled) {}
  void Show(const std::string& what, const experiments::SweepProgress& p) {
    if (!enabled_) return;
    constexpr int kWidth = 30;
    const int filled = p.total > 0 ? kWidth * p.done / p.total : 0;
    std::string eta = "--:--";
    if (p.rollouts > 0 && p.total > p.done) {
      const int s = static_cast<int>((p.total - p.done) * p.elapsed_s / p.rollouts + 0.5);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%d:%02d", s / 60, s % 60);
      eta = buf;
    }
    std::fprintf(stderr, "\r%s [%s%s] %d/%d  %d rollouts  ETA %s ", what.c_str(), std::string(static_cast<size_t>(filled), '#').c_str(),
                 std::string(static_cast<size_t>(kWidth - filled), '.').c_str(), p.done, p.total, p.rollouts, eta.c_str());
    std::fflush(stderr);
    shown_ = true;
  }
  void Done() {
    if (shown_) std::fputs("\r\033[K", stderr);
    shown_ = false;
  }

 private:
  bool enabled_;
  bool shown_ = false;
};

constexpr long long kMaxSetBytes = 1LL << 30;

// "i/N" with 0 <= i < N.
Status ParseShard(const std::string& text, int* index, int* count) {
  const size_t slash = text.find('/');
  try {
    size_t used_i = 0, used_n = 0;
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    *index = std::stoi(text.substr(0, slash), &used_i);
    *count = std::stoi(text.substr(slash + 1), &used_n);
    if (used_i != slash || used_n != text.size() - slash - 1) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    return Error{"--shard: '" + text + "' is not i/N"};
  }
  if (*count < 1 || *index < 0 || *index >= *count) return Error{"--shard: '" + text + "' needs 0 <= i < N"};
  return Status::Ok();
}

// After every rank finished its shard: the counts summed over ranks, and rank 0 merges the
// ranks' CSVs into OUT.csv (the unsharded file) and removes them.
Status MergeRanks(const std::string& out_csv, const Ranks& ranks, experiments::SweepCounts* counts) {
  BarrierRanks();
  int v[] = {counts->points, counts->rollouts, counts->resumed, counts->plausible, counts->implausible, counts->unstable,
             counts->errors};
  SumOverRanks(v, 7);
  *counts = {v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
  if (ranks.rank != 0) return Status::Ok();
  std::vector<std::string> parts;
  for (int r = 0; r < ranks.size; ++r) parts.push_back(out_csv + ".rank" + std::to_string(r));
  Expected<experiments::ResultsCsvContents> merged = experiments::MergeResults(parts);
  if (!merged) return Error{merged.error()};
  std::error_code ec;
  std::filesystem::remove(out_csv, ec);  // a resumed run's earlier merge
  if (Status st = experiments::WriteResults(out_csv, *merged); !st) return st;
  for (const std::string& p : parts) std::filesystem::remove(p, ec);
  return Status::Ok();
}

// The shape given, its range and its step, or an error naming the option.
Expected<std::pair<experiments::WeightShape, experiments::WeightRange>> ShapeFromArgs(const SweepArgs& a) {
  const std::span<const experiments::WeightShapeKind> kinds = experiments::AllWeightShapes();
  size_t k = 0;
  while (k < kinds.size() && a.shapes[k].empty()) ++k;
  Expected<experiments::WeightShape> shape = experiments::WeightShape::Parse(kinds[k], a.shapes[k]);
  if (!shape) return std::move(shape).take_error();
  experiments::WeightRange range;
  if (a.range.empty()) return Error{"--range LO:HI is required"};
  if (Status st = experiments::ParseInterval(a.range, "--range", &range); !st) return Error{st.error()};
  if (kinds[k].dims > 0) {
    if (a.step <= 0) return Error{"--step S (> 0) is required"};
    range.step = a.step;
  }
  return std::make_pair(std::move(shape).value(), range);
}

// What to sweep (phase 2 of RunSweep): the mode's points, presets or limit rays, every name and
// number the user typed checked before the (slow) humanoid is built.
struct SweepPlan {
  std::string mode;  // SweepSummary::mode
  std::vector<experiments::WeightPoint> points;
  std::vector<experiments::WeightPreset> presets;
  std::vector<experiments::Ray> rays;  // --limits
  experiments::LimitSearchOptions limit_options;
};

Expected<SweepPlan> PlanSweep(const SweepArgs& a, const gait::GaitSet& set, const std::vector<std::string>& names) {
  SweepPlan plan;
  if (a.limits) {
    plan.mode = "limits";
    if (!a.range.empty()) return Error{"--range does not apply to --limits (its search range is 0..--max-weight)"};
    int origin = -1;
    if (a.origin != "average") {
      origin = set.Find(a.origin);
      if (origin < 0) {
        std::string all;
        for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
        return Error{a.set + ": --origin: unknown gait '" + a.origin + "' (the set has: " + all + ")"};
      }
    }
    if (origin >= 0 && names.size() < 2) return Error{a.set + ": --origin " + a.origin + " needs a second gait to aim at"};
    plan.limit_options.max_t = a.max_weight;
    plan.limit_options.tolerance = a.tolerance;
    if (a.step > 0) plan.limit_options.bracket_step = a.step;
    if (std::string why; !plan.limit_options.IsValid(&why)) return Error{why};
    plan.rays = experiments::LimitRays(names, origin);
  } else if (!a.presets.empty()) {
    plan.mode = "presets";
    Expected<std::vector<experiments::WeightPreset>> p = experiments::ReadPresets(a.presets, names);
    if (!p) return std::move(p).take_error();
    plan.presets = std::move(p).value();
    for (const experiments::WeightPreset& preset : plan.presets) {
      plan.points.push_back(experiments::MakePoint(static_cast<int>(plan.points.size()), names, preset.weights));
    }
  } else {
    Expected<std::pair<experiments::WeightShape, experiments::WeightRange>> shape = ShapeFromArgs(a);
    if (!shape) return std::move(shape).take_error();
    Expected<std::vector<experiments::WeightPoint>> p = shape->first.Sample(names, shape->second);
    if (!p) return Error{a.set + ": " + p.error()};
    plan.points = std::move(p).value();
    plan.mode = shape->first.kind->name;
  }
  return plan;
}

// Runs the plan on the open sweep (phase 4): the limit search round by round, or every point
// (and the presets' JUnit file). Fills the summary's limits and `stopped`; `stage` names the
// round for the progress bar.
Status RunPlan(const SweepArgs& a, const SweepPlan& plan, experiments::Sweep* sweep, std::string* stage,
               experiments::SweepSummary* summary) {
  std::string run_error;
  if (a.limits) {
    summary->rays = plan.rays;
    summary->limit_options = plan.limit_options;
    int round = 0;
    summary->limits = experiments::SearchLimits(plan.rays, plan.limit_options, [&](const std::vector<std::vector<double>>& batch)
                                                    -> std::optional<std::vector<bool>> {
      *stage = "limits, round " + std::to_string(++round);
      Expected<experiments::Sweep::Outcome> out = sweep->Run(batch);
      if (!out) run_error = out.error();
      if (!out || out->stopped) return std::nullopt;
      std::vector<bool> plausible;
      for (const experiments::PointResult& r : out->results) plausible.push_back(r.plausible());
      return plausible;
    });
    summary->stopped = summary->limits.stopped && run_error.empty();
  } else {
    std::vector<std::vector<double>> weights;
    for (const experiments::WeightPoint& p : plan.points) weights.push_back(p.weights);
    Expected<experiments::Sweep::Outcome> out = sweep->Run(weights);
    if (!out) run_error = out.error();
    summary->stopped = out && out->stopped;
    if (out && !out->stopped && !a.junit.empty()) {
      const std::string suite = "gaitspace.presets." + std::filesystem::path(a.set).stem().string();
      if (Status st = base::WriteTextFile(a.junit, experiments::JunitXml(suite, plan.presets, out->results)); !st) {
        run_error = st.error();
      }
    }
  }
  if (!run_error.empty()) return Error{run_error};
  return Status::Ok();
}

// The summary line, the limits found and the exit code (phase 6).
int ReportSweep(const SweepArgs& a, const experiments::SweepSummary& summary, bool quiet) {
  const experiments::SweepCounts& c = summary.counts;
  if (summary.stopped) {
    std::fprintf(stderr, "gaitspace: sweep stopped by signal: %d points in %s; run again with --resume to continue\n",
                 c.points, summary.csv_path.c_str());
    return kExitInterrupted;
  }
  bool failed = c.errors > 0 || c.unstable > 0;
  if (!quiet) {
    std::printf("%s: %d points (%d rollouts, %d resumed): %d plausible, %d implausible, %d unstable, %d errors; %.1f s on %d jobs\n",
                summary.csv_path.c_str(), c.points, c.rollouts, c.resumed, c.plausible, c.implausible, c.unstable, c.errors,
                summary.wall_time_s, summary.jobs);
  }
  for (size_t r = 0; r < summary.limits.rays.size(); ++r) {
    const experiments::RayLimit& l = summary.limits.rays[r];
    if (l.kind == experiments::LimitKind::kImplausibleAtOrigin) failed = true;
    if (quiet) continue;
    if (l.kind == experiments::LimitKind::kFound) {
      std::printf("  %-16s limit %.4g (plausible to %.4g, not at %.4g; %zu points)\n", summary.rays[r].name.c_str(),
                  l.last_plausible_t, l.last_plausible_t, l.first_implausible_t, l.t.size());
    } else {
      std::printf("  %-16s %s (%zu points)\n", summary.rays[r].name.c_str(), experiments::LimitKindName(l.kind), l.t.size());
    }
  }
  if (!a.limits) failed = failed || c.plausible < c.points;
  return failed ? kExitSomeFailed : kExitOk;
}

int RunSweep(const SweepArgs& a) {
  const int modes = static_cast<int>(std::count_if(a.shapes.begin(), a.shapes.end(), [](const std::string& s) { return !s.empty(); })) +
                    a.limits + !a.presets.empty();
  if (modes != 1) return Fail("sweep: give exactly one of " + experiments::WeightShapeFlags() + ", --limits, --presets");
  if (!a.junit.empty() && a.presets.empty()) return Fail("--junit needs --presets (one test case per preset)");
  if (a.out_csv.empty() && a.presets.empty()) return Fail("sweep: -o OUT.csv is required");
  // Presets for CI: the CSV goes next to the JUnit file unless -o names one.
  const std::string out_csv = !a.out_csv.empty() ? a.out_csv : (a.junit.empty() ? a.presets : a.junit) + ".csv";
  Expected<controllers::JudgeOptions> judge = a.judge.ToOptions();
  if (!judge) return Fail(judge.error());
  Expected<gait::GaitSet> set = gait::ReadGaitSet(a.set);
  if (!set) return Fail(set.error());
  int shard_index = 0, shard_count = 1;
  if (!a.shard.empty()) {
    if (Status st = ParseShard(a.shard, &shard_index, &shard_count); !st) return Fail(st.error());
    if (a.limits) return Fail("--shard does not apply to --limits (each round depends on the one before)");
  }
  // Under mpirun each rank is one shard with a CSV of its own; rank 0 merges them at the end.
  const Ranks ranks = CurrentRanks();
  if (ranks.size > 1) {
    if (!a.shard.empty()) return Fail("--shard does not apply under mpirun (each rank is a shard)");
    if (a.limits) return Fail("--limits does not run under mpirun (each round depends on the one before)");
    if (!a.resume && std::filesystem::exists(out_csv)) return Fail(out_csv + ": exists (give --resume to continue it, or remove it)");
    shard_index = ranks.rank;
    shard_count = ranks.size;
  }
  const std::string rank_csv = ranks.size > 1 ? out_csv + ".rank" + std::to_string(ranks.rank) : out_csv;
  Expected<std::string> set_bytes = base::ReadTextFile(a.set, kMaxSetBytes);
  if (!set_bytes) return Fail(set_bytes.error());
  const std::vector<std::string> names = experiments::GaitNames(*set);

  Expected<SweepPlan> plan = PlanSweep(a, *set, names);
  if (!plan) return Fail(plan.error());

  const int jobs = a.jobs > 0 ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
  ProgressBar bar(!a.quiet && ::isatty(STDERR_FILENO));
  std::string stage = "sweep";
  experiments::SweepOptions options;
  options.csv_path = rank_csv;
  // The presets' default CSV is a by-product of the JUnit report: each CI run starts it anew.
  if (std::error_code ec; a.out_csv.empty() && !a.resume) std::filesystem::remove(out_csv, ec);
  options.resume = a.resume;
  options.jobs = jobs;
  options.metadata =
      experiments::MakeSweepMetadata(a.judge.cycles, *set_bytes, judge->check.thresholds, shard_index, shard_count);
  experiments::SetJudgeFields(a.judge.controller, judge->check, &options.metadata);
  options.shard_index = shard_index;
  options.shard_count = shard_count;
  options.stop = &g_stop;
  options.progress = [&](const experiments::SweepProgress& p) { bar.Show(stage, p); };
  // The CSV is opened (and a resumed one checked) before the humanoid is built: a refused file
  // fails at once.
  std::unique_ptr<experiments::BlendEvaluator> ev;
  Expected<experiments::Sweep> sweep = experiments::Sweep::Open(
      names, [&ev](const experiments::WeightPoint& p) { return ev->Evaluate(p); }, options);
  if (!sweep) return Fail(sweep.error());
  Expected<experiments::BlendEvaluator> evaluator = experiments::BlendEvaluator::Create(*set, *judge, a.set);
  if (!evaluator) return Fail(evaluator.error());
  ev = std::make_unique<experiments::BlendEvaluator>(std::move(evaluator).value());
  InstallSignalHandlers();

  experiments::SweepSummary summary;
  summary.set_path = a.set;
  summary.csv_path = out_csv;
  summary.mode = plan->mode;
  summary.gaits = names;
  summary.jobs = jobs;
  Status ran = RunPlan(a, *plan, &*sweep, &stage, &summary);
  bar.Done();
  if (!ran) return Fail(ran.error());
  summary.counts = sweep->counts();
  summary.wall_time_s = sweep->elapsed_s();
  if (!summary.stopped) {
    if (Status st = sweep->Finish(); !st) return Fail(st.error());
  }
  if (ranks.size > 1 && !summary.stopped) {
    if (Status st = MergeRanks(out_csv, ranks, &summary.counts); !st) return Fail(st.error());
  }
  if (!a.summary.empty() && ranks.rank == 0) {
    if (Status st = experiments::WriteSummary(a.summary, summary); !st) return Fail(st.error());
  }
  return ReportSweep(a, summary, a.quiet || ranks.rank != 0);
}

}  // namespace

void RegisterSweep(CLI::App& app, Runner* run) {
  auto a = std::make_shared<SweepArgs>();
  std::string shapes;
  for (const experiments::WeightShapeKind& k : experiments::AllWeightShapes()) shapes += std::string(k.name) + ", ";
  CLI::App* sub = app.add_subcommand("sweep", "Judge many blends of a gait set (" + shapes + "limits)");
  sub->add_option("set", a->set, "Gait set JSON")->required();
  for (size_t k = 0; k < a->shapes.size(); ++k) {
    const experiments::WeightShapeKind& kind = experiments::AllWeightShapes()[k];
    CLI::Option* o = sub->add_option("--" + std::string(kind.name), a->shapes[k], std::string(kind.sweep_help));
    if (kind.num_gaits == 0) o->type_name("INT")->check(CLI::Range(1, experiments::kMaxPoints));  // a point count
  }
  sub->add_flag("--limits", a->limits, "Search the extrapolation limit along every gait's direction, both ways");
  sub->add_option("--origin", a->origin, "--limits from 'average' or from gait NAME toward each other gait")
      ->capture_default_str();
  sub->add_option("--range", a->range, "LO:HI of t (line, direction, grid) or of every weight (samples)");
  sub->add_option("--step", a->step, "Step of t over --range; with --limits the bracketing step (default 0.5)");
  sub->add_option("--max-weight", a->max_weight, "--limits: search t in [0, max]")->capture_default_str();
  sub->add_option("--tolerance", a->tolerance, "--limits: width of the final bracket")->capture_default_str();
  sub->add_option("--presets", a->presets, "PRESETS.toml: judge named weight presets ([presets] name = \"tired=1.5\")");
  sub->add_option("--junit", a->junit, "With --presets: write JUnit XML, one test case per preset (CSV: OUT.xml.csv)");
  sub->add_option("-o,--output", a->out_csv, "Results CSV (one row per point, flushed as it finishes)");
  sub->add_option("--summary", a->summary, "Write a JSON summary (counts, limits, wall time)");
  sub->add_option("--shard", a->shard, "i/N: evaluate only the points whose id % N == i (merge the N CSVs with `merge`)");
  sub->add_option("--jobs", a->jobs, "Worker threads (default: hardware threads)")->check(CLI::Range(1, 1024));
  sub->add_flag("--resume", a->resume, "Continue OUT.csv: skip its finished points");
  a->judge.AddCycles(sub, "Strides of each blend's reference");
  a->judge.AddThresholds(sub);
  a->judge.AddController(sub, {"whole_body", "none"},
                         "The forward tier: whole_body (the default tracker, judged as by `check`) or none (kinematic "
                         "and inverse-dynamics tiers only: 2.5x faster)");
  a->judge.AddMass(sub);
  a->judge.AddFeet(sub);
  sub->add_flag("--quiet", a->quiet, "No progress bar and no summary line");
  sub->callback([a, run] { *run = [a] { return RunSweep(*a); }; });
}

}  // namespace gaitspace::cli
