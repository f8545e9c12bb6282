#include "experiments/sweep.h"

#include <cassert>
#include <filesystem>

#include "experiments/parallel_runner.h"
#include "gaitspace/physics/metrics.h"

namespace gaitspace::experiments {

std::vector<std::string> GaitNames(const gait::GaitSet& set) {
  std::vector<std::string> names;
  for (const gait::GaitModel& g : set.gaits) names.push_back(g.name);
  return names;
}

PointResult ToPointResult(const WeightPoint& point, const Expected<physics::CheckResult>& check) {
  PointResult r;
  r.id = point.id;
  r.key = point.key;
  r.weights = point.weights;
  r.metrics.resize(physics::AllMetrics().size());
  if (!check) {
    r.verdict = PointVerdict::kError;
    r.reasons = {check.error()};
    return r;
  }
  const std::span<const physics::MetricInfo> all = physics::AllMetrics();
  for (size_t i = 0; i < all.size(); ++i) r.metrics[i] = check->metrics.Get(all[i].name);
  r.verdict = ToPointVerdict(check->verdict.kind);
  r.reasons = check->verdict.reasons;
  return r;
}

Expected<BlendEvaluator> BlendEvaluator::Create(gait::GaitSet set, const controllers::JudgeOptions& options,
                                                std::string name) {
  Expected<controllers::Subject> subject = controllers::Subject::FromSet(std::move(set), options, std::move(name));
  if (!subject) return std::move(subject).take_error();
  return BlendEvaluator(std::move(subject).value());
}

PointResult BlendEvaluator::Evaluate(const WeightPoint& point) const {
  return ToPointResult(point, subject_.Check(point.weights));
}

bool SweepOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (csv_path.empty()) return fail("sweep: no output CSV given");
  if (jobs < 1) return fail("--jobs must be >= 1");
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
    return fail("--shard i/N needs 0 <= i < N");
  }
  return true;
}

Sweep::Sweep(std::vector<std::string> names, PointEvaluator evaluate, SweepOptions options, ResultsCsvWriter writer)
    : names_(std::move(names)),
      evaluate_(std::move(evaluate)),
      options_(std::move(options)),
      writer_(std::move(writer)),
      start_(std::chrono::steady_clock::now()) {}

Expected<Sweep> Sweep::Open(std::vector<std::string> gait_names, PointEvaluator evaluate, SweepOptions options) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  const std::string& path = options.csv_path;
  std::error_code ec;
  bool exists = std::filesystem::exists(path, ec);
  if (exists && !options.resume) return Error{path + ": exists (give --resume to continue it, or remove it)"};
  // Killed between creating the file and writing its header: nothing to resume.
  if (exists && std::filesystem::file_size(path, ec) == 0 && !ec) exists = !std::filesystem::remove(path, ec);
  if (!exists) {
    Expected<ResultsCsvWriter> w = ResultsCsvWriter::Create(path, gait_names, options.metadata);
    if (!w) return std::move(w).take_error();
    return Sweep(std::move(gait_names), std::move(evaluate), std::move(options), std::move(w).value());
  }
  Expected<ResultsCsvContents> contents = ReadResultsCsv(path, gait_names);
  if (!contents) return std::move(contents).take_error();
  if (contents->metadata.empty() && !options.metadata.empty()) {
    return Error{path + ":1: no metadata line (written before sweeps recorded their options): start a new sweep"};
  }
  if (const std::optional<std::string> field = FirstMetadataDifference(contents->metadata, options.metadata)) {
    return Error{MetadataMismatch(path, contents->metadata, options.metadata, *field,
                                  "; --resume needs the options the sweep was started with")};
  }
  std::map<int, PointResult> resumed;
  for (PointResult& r : contents->rows) {
    const int id = r.id;
    const int want = options.shard_index + static_cast<int>(resumed.size()) * options.shard_count;
    if (id != want) {
      return Error{path + ": row " + std::to_string(resumed.size() + 1) + " has id " + std::to_string(id) +
                   ", expected " + std::to_string(want) + " (not a sweep's file, or edited)"};
    }
    resumed.emplace(id, std::move(r));
  }
  Expected<ResultsCsvWriter> w = ResultsCsvWriter::Continue(path, contents->valid_bytes);
  if (!w) return std::move(w).take_error();
  Sweep s(std::move(gait_names), std::move(evaluate), std::move(options), std::move(w).value());
  s.resumed_ = std::move(resumed);
  return s;
}

void Sweep::Count(const PointResult& r) {
  ++counts_.points;
  switch (r.verdict) {
    case PointVerdict::kPlausible: ++counts_.plausible; break;
    case PointVerdict::kImplausible: ++counts_.implausible; break;
    case PointVerdict::kUnstable: ++counts_.unstable; break;
    case PointVerdict::kError: ++counts_.errors; break;
  }
}

double Sweep::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

Expected<Sweep::Outcome> Sweep::Run(const std::vector<std::vector<double>>& weights) {
  std::vector<WeightPoint> points;  // this shard's
  for (size_t k = 0; k < weights.size(); ++k) {
    const std::vector<double>& w = weights[k];
    assert(w.size() == names_.size());
    const int id = next_id_ + static_cast<int>(k);
    if (!IsOwn(id)) continue;
    points.push_back(MakePoint(id, names_, w));
    const auto it = resumed_.find(points.back().id);
    if (it != resumed_.end() && it->second.key != points.back().key) {
      return Error{options_.csv_path + ": row of point " + std::to_string(it->first) + " is '" + it->second.key +
                   "', this sweep's point " + std::to_string(it->first) + " is '" + points.back().key +
                   "' (the file belongs to another sweep)"};
    }
  }
  Outcome out;
  out.results.reserve(points.size());
  Status write_status;
  ParallelRun<PointResult> run;
  run.count = static_cast<int>(points.size());
  run.jobs = options_.jobs;
  run.stop = options_.stop;
  // Resumed points are answered from their rows (taken out of resumed_ before the run starts,
  // so workers only read their own copies).
  std::vector<std::optional<PointResult>> from_file(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const auto it = resumed_.find(points[i].id);
    if (it == resumed_.end()) continue;
    from_file[i] = std::move(it->second);
    resumed_.erase(it);
  }
  run.evaluate = [&](int i) {
    const size_t k = static_cast<size_t>(i);
    return from_file[k] ? *from_file[k] : evaluate_(points[k]);
  };
  run.deliver = [&](int i, PointResult&& r) -> bool {
    const size_t k = static_cast<size_t>(i);
    if (from_file[k]) {
      ++counts_.resumed;
    } else {
      ++counts_.rollouts;
      if (write_status.ok()) write_status = writer_.Write(r);
    }
    Count(r);
    out.results.push_back(std::move(r));
    if (options_.progress) {
      options_.progress({static_cast<int>(out.results.size()), run.count, counts_.rollouts, counts_.resumed,
                         elapsed_s()});
    }
    return write_status.ok();  // a row that cannot be saved stops the sweep (disk full)
  };
  const int delivered = RunInOrder(run);
  out.stopped = delivered < run.count;
  next_id_ = out.stopped ? points[static_cast<size_t>(delivered)].id : next_id_ + static_cast<int>(weights.size());
  if (!write_status.ok()) return Error{write_status.error()};
  return out;
}

Status Sweep::Finish() const {
  if (resumed_.empty()) return Status::Ok();
  return Error{options_.csv_path + ": " + std::to_string(resumed_.size()) + " rows from point " +
               std::to_string(resumed_.begin()->first) + " on are not points of this sweep (another sweep's file)"};
}

}  // namespace gaitspace::experiments
