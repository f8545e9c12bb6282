#include "experiments/experiment_config.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <set>

#include <toml++/toml.h>

#include "gaitspace/base/exact_number.h"
#include "gaitspace/motion/bvh_reader.h"
#include "gaitspace/physics/metrics.h"

namespace gaitspace::experiments {

namespace {

namespace fs = std::filesystem;

std::string Where(std::string_view source, const toml::source_region& r) {
  return std::string(source) + ":" + std::to_string(r.begin.line);
}

std::string Resolve(const std::string& path, const std::string& dir, const std::string& shared) {
  constexpr std::string_view kShared = "{shared}";
  if (path.rfind(kShared, 0) == 0) {
    // "{shared}", "{shared}/x" and "{shared}x" (found by fuzzing: "{shared}" alone threw).
    std::string rest = path.substr(kShared.size());
    while (!rest.empty() && rest.front() == '/') rest.erase(0, 1);
    return (fs::path(shared) / rest).lexically_normal().string();
  }
  return fs::path(path).is_absolute() ? path : (fs::path(dir) / path).lexically_normal().string();
}

// Reads the keys of one table with type checks; every key must be known.
class TableReader {
 public:
  TableReader(const toml::table& t, std::string_view source, std::string prefix)
      : t_(t), source_(source), prefix_(std::move(prefix)) {}

  Status Check(const std::set<std::string>& known) const {
    for (const auto& [key, node] : t_) {
      if (!known.count(std::string(key.str()))) {
        return Error{Where(source_, key.source()) + ": unknown key '" + prefix_ + std::string(key.str()) + "'"};
      }
    }
    return Status::Ok();
  }
  Status String(const char* key, std::string* out) const {
    const toml::node* n = t_.get(key);
    if (!n) return Status::Ok();
    if (!n->is_string()) return Bad(n, key, "a string");
    *out = n->as_string()->get();
    return Status::Ok();
  }
  Status Strings(const char* key, std::vector<std::string>* out) const {
    const toml::node* n = t_.get(key);
    if (!n) return Status::Ok();
    const toml::array* a = n->as_array();
    if (!a) return Bad(n, key, "an array of strings");
    out->clear();
    for (const toml::node& e : *a) {
      if (!e.is_string()) return Bad(&e, key, "an array of strings");
      out->push_back(e.as_string()->get());
    }
    return Status::Ok();
  }
  Status Number(const char* key, std::optional<double>* out) const {
    const toml::node* n = t_.get(key);
    if (!n) return Status::Ok();
    const std::optional<double> v = n->value<double>();
    if (!v || n->is_boolean() || !std::isfinite(*v)) return Bad(n, key, "a number");
    *out = *v;
    return Status::Ok();
  }
  Status Integer(const char* key, std::optional<int>* out) const {
    const toml::node* n = t_.get(key);
    if (!n) return Status::Ok();
    if (!n->is_integer()) return Bad(n, key, "a whole number");
    const int64_t v = n->as_integer()->get();
    // Not wrapped into an int: 4294967297 cycles is an error, not 1.
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) return Bad(n, key, "a whole number in int range");
    *out = static_cast<int>(v);
    return Status::Ok();
  }
  Status Pair(const char* key, std::optional<std::pair<double, double>>* out) const {
    const toml::node* n = t_.get(key);
    if (!n) return Status::Ok();
    const toml::array* a = n->as_array();
    if (!a || a->size() != 2 || !a->get(0)->value<double>() || !a->get(1)->value<double>()) {
      return Bad(n, key, "[lo, hi]");
    }
    *out = std::make_pair(*a->get(0)->value<double>(), *a->get(1)->value<double>());
    return Status::Ok();
  }
  const toml::node* Node(const char* key) const { return t_.get(key); }

 private:
  Status Bad(const toml::node* n, const char* key, const char* want) const {
    return Error{Where(source_, n->source()) + ": " + prefix_ + key + ": expected " + want};
  }
  const toml::table& t_;
  std::string_view source_;
  std::string prefix_;
};

#define GS_TRY(expr)                   \
  do {                                 \
    if (Status st_ = (expr); !st_) return Error{st_.error()}; \
  } while (0)

std::string Num(double v) { return base::FormatExact(v); }

}  // namespace

Expected<ExperimentConfig> ParseExperimentConfig(std::string_view text, std::string_view source,
                                                 const std::string& dir, const std::string& shared) {
  toml::table doc;
  try {
    doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    return Error{Where(source, e.source()) + ": " + std::string(e.description())};
  }
  ExperimentConfig c;
  const TableReader top(doc, source, "");
  GS_TRY(top.Check({"name", "description", "set", "sweep", "plots", "export"}));
  GS_TRY(top.String("name", &c.name));
  GS_TRY(top.String("description", &c.description));
  if (c.name.empty() || c.name.find('/') != std::string::npos) {
    return Error{std::string(source) + ":1: name: expected a non-empty name without '/'"};
  }
  auto table = [&](const char* key, const toml::table** out) -> Status {
    *out = nullptr;
    const toml::node* n = top.Node(key);
    if (!n) return Status::Ok();
    if (!n->is_table()) return Error{Where(source, n->source()) + ": " + key + ": expected a table"};
    *out = n->as_table();
    return Status::Ok();
  };
  const toml::table *set = nullptr, *sweep = nullptr, *plots = nullptr, *exp = nullptr;
  GS_TRY(table("set", &set));
  GS_TRY(table("sweep", &sweep));
  GS_TRY(table("plots", &plots));
  GS_TRY(table("export", &exp));
  if (!set) return Error{std::string(source) + ":1: [set]: missing (clips or file)"};
  if (!sweep) return Error{std::string(source) + ":1: [sweep]: missing"};
  {
    const TableReader r(*set, source, "set.");
    GS_TRY(r.Check({"clips", "file", "fit_args"}));
    GS_TRY(r.Strings("clips", &c.clip_globs));
    GS_TRY(r.String("file", &c.set_file));
    GS_TRY(r.Strings("fit_args", &c.fit_args));
    if (c.clip_globs.empty() == c.set_file.empty()) {
      return Error{Where(source, set->source()) + ": [set]: give exactly one of clips and file"};
    }
    for (std::string& g : c.clip_globs) g = Resolve(g, dir, shared);
    if (!c.set_file.empty()) c.set_file = Resolve(c.set_file, dir, shared);
  }
  {
    const TableReader r(*sweep, source, "sweep.");
    GS_TRY(r.Check({"mode", "gaits", "origin", "range", "step", "samples", "max_weight", "tolerance", "cycles", "jobs",
                    "thresholds", "controller"}));
    GS_TRY(r.String("mode", &c.mode));
    GS_TRY(r.Strings("gaits", &c.gaits));
    GS_TRY(r.String("origin", &c.origin));
    GS_TRY(r.Pair("range", &c.range));
    GS_TRY(r.Number("step", &c.step));
    GS_TRY(r.Integer("samples", &c.samples));
    GS_TRY(r.Number("max_weight", &c.max_weight));
    GS_TRY(r.Number("tolerance", &c.tolerance));
    GS_TRY(r.Integer("cycles", &c.cycles));
    GS_TRY(r.Integer("jobs", &c.jobs));
    GS_TRY(r.String("thresholds", &c.thresholds));
    if (!c.thresholds.empty()) c.thresholds = Resolve(c.thresholds, dir, shared);
    GS_TRY(r.String("controller", &c.controller));
    const std::string where = Where(source, sweep->source()) + ": sweep.";
    if (!c.controller.empty() && c.controller != "whole_body" && c.controller != "none") {
      return Error{where + "controller: expected whole_body or none"};
    }
    const WeightShapeKind* kind = FindWeightShape(c.mode);
    if (c.mode != "limits" && !kind) {
      std::string modes = "limits";
      const std::span<const WeightShapeKind> kinds = AllWeightShapes();
      for (size_t k = 0; k < kinds.size(); ++k) modes += (k + 1 == kinds.size() ? " or " : ", ") + std::string(kinds[k].name);
      return Error{where + "mode: expected " + modes};
    }
    const size_t want = kind ? static_cast<size_t>(kind->num_gaits) : 0;
    if (c.gaits.size() != want) return Error{where + "gaits: mode " + c.mode + " needs " + std::to_string(want) + " gaits"};
  }
  if (plots) {
    const TableReader r(*plots, source, "plots.");
    GS_TRY(r.Check({"metrics", "formats"}));
    GS_TRY(r.Strings("metrics", &c.plot_metrics));
    GS_TRY(r.Strings("formats", &c.plot_formats));
    for (const std::string& m : c.plot_metrics) {
      if (!physics::FindMetric(m)) return Error{Where(source, plots->source()) + ": plots.metrics: unknown metric '" + m + "'"};
    }
    for (const std::string& f : c.plot_formats) {
      if (f != "svg" && f != "png") return Error{Where(source, plots->source()) + ": plots.formats: expected svg or png, not '" + f + "'"};
    }
  }
  if (exp) {
    const TableReader r(*exp, source, "export.");
    GS_TRY(r.Check({"min_margin", "cycles", "fps"}));
    GS_TRY(r.Number("min_margin", &c.export_min_margin));
    GS_TRY(r.Integer("cycles", &c.export_cycles));
    GS_TRY(r.Number("fps", &c.export_fps));
    c.do_export = true;
  }
  return c;
}

Expected<ExperimentConfig> ReadExperimentConfig(const std::string& path) {
  Expected<std::string> text = base::ReadTextFile(path, 1 << 20);
  if (!text) return std::move(text).take_error();
  const std::string dir = fs::path(path).parent_path().string();
  const char* env = std::getenv("GAITSPACE_SHARED_DATA");
  const std::string shared =
      env && *env ? env : (fs::absolute(dir.empty() ? "." : dir) / "../../shared/data").lexically_normal().string();
  return ParseExperimentConfig(*text, path, dir.empty() ? "." : dir, shared);
}

WeightShape ExperimentShape(const ExperimentConfig& c) {
  return {FindWeightShape(c.mode), c.gaits, c.samples.value_or(64)};
}

std::string ExperimentSetPath(const ExperimentConfig& c, const std::string& out_dir) {
  return c.set_file.empty() ? (fs::path(out_dir) / "set.json").string() : c.set_file;
}
std::string ExperimentCsvPath(const std::string& out_dir) { return (fs::path(out_dir) / "results.csv").string(); }
std::string ExperimentSummaryPath(const std::string& out_dir) { return (fs::path(out_dir) / "summary.json").string(); }

std::vector<ExperimentStep> SetUpSteps(const ExperimentConfig& c, const std::vector<std::string>& clips,
                                       const std::string& out_dir) {
  if (!c.set_file.empty()) return {};
  ExperimentStep fit{"fit", {"fit"}, false};
  fit.args.insert(fit.args.end(), clips.begin(), clips.end());
  fit.args.insert(fit.args.end(), c.fit_args.begin(), c.fit_args.end());
  fit.args.insert(fit.args.end(), {"-o", ExperimentSetPath(c, out_dir)});
  return {fit};
}

std::vector<ExperimentStep> SweepSteps(const ExperimentConfig& c, const std::vector<std::string>& names,
                                       const std::string& out_dir, bool resume) {
  const std::string set = ExperimentSetPath(c, out_dir), csv = ExperimentCsvPath(out_dir);
  ExperimentStep sweep{"sweep", {"sweep", set}, true};
  std::vector<std::string>& a = sweep.args;
  if (c.mode == "limits") {
    a.insert(a.end(), {"--limits", "--origin", c.origin});
    if (c.max_weight) a.insert(a.end(), {"--max-weight", Num(*c.max_weight)});
    if (c.tolerance) a.insert(a.end(), {"--tolerance", Num(*c.tolerance)});
  } else {
    const std::vector<std::string> shape = ExperimentShape(c).Args();
    a.insert(a.end(), shape.begin(), shape.end());
  }
  if (c.range) a.insert(a.end(), {"--range", Num(c.range->first) + ":" + Num(c.range->second)});
  if (c.step) a.insert(a.end(), {"--step", Num(*c.step)});
  if (c.cycles) a.insert(a.end(), {"--cycles", std::to_string(*c.cycles)});
  if (c.jobs) a.insert(a.end(), {"--jobs", std::to_string(*c.jobs)});
  if (!c.thresholds.empty()) a.insert(a.end(), {"--thresholds", c.thresholds});
  if (!c.controller.empty()) a.insert(a.end(), {"--controller", c.controller});
  a.insert(a.end(), {"-o", csv, "--summary", ExperimentSummaryPath(out_dir)});
  if (resume) a.push_back("--resume");
  std::vector<ExperimentStep> steps = {sweep};

  // Plots: a limit search gives one line per other gait (from an origin gait) or one direction
  // per gait (from the average); a surface (grid) one heat map, x and y as the config orders its
  // gaits; other sweeps what plot detects.
  std::vector<std::vector<std::string>> selections;
  if (c.mode == "limits") {
    for (const std::string& g : names) {
      if (g == c.origin) continue;
      selections.push_back(c.origin == "average" ? std::vector<std::string>{"--direction", g}
                                                 : std::vector<std::string>{"--line", c.origin + ":" + g});
    }
  } else if (const WeightShape shape = ExperimentShape(c); shape.kind->dims == 2) {
    selections.push_back(shape.Args());
  } else {
    selections.push_back({});
  }
  for (const std::string& m : c.plot_metrics) {
    for (const std::vector<std::string>& s : selections) {
      std::string stem = m;
      if (!s.empty() && c.mode == "limits") stem = (c.origin == "average" ? "dir_" : "line_") + (c.origin == "average" ? "" : c.origin + "_") +
                             s[1].substr(s[1].find(':') + 1) + "_" + m;
      for (const std::string& f : c.plot_formats) {
        ExperimentStep plot{"plot", {"plot", csv, "--metric", m, "-o", (fs::path(out_dir) / (stem + "." + f)).string()}, false};
        plot.args.insert(plot.args.end(), s.begin(), s.end());
        steps.push_back(plot);
      }
    }
  }
  if (c.do_export) {
    ExperimentStep e{"export", {"export", csv, "--plausible", "-o", (fs::path(out_dir) / "export").string(), "--set", set}, false};
    if (c.export_min_margin) e.args.insert(e.args.end(), {"--min-margin", Num(*c.export_min_margin)});
    if (c.export_cycles) e.args.insert(e.args.end(), {"--cycles", std::to_string(*c.export_cycles)});
    if (c.export_fps) e.args.insert(e.args.end(), {"--fps", Num(*c.export_fps)});
    steps.push_back(e);
  }
  return steps;
}

}  // namespace gaitspace::experiments
