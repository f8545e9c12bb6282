// The sweep engine (issue 5): judge many blends of one gait set, in parallel, with every
// finished point on disk.
//
// BlendEvaluator judges one weight vector on the pipeline of `check` (controllers/subject.h:
// the set's subject, built once, with the humanoid and mjModel); Evaluate is const and
// re-entrant, so N worker threads share that one const mjModel*. Each call owns its mutable
// state: the check allocates its own mjData (InverseDynamics and each rollout their own model
// copy and mjData), and nothing in it keeps static mutable state (checked for MuJoCo 2.2.2; see
// README: MuJoCo's own warning text buffer is the one shared piece, and warnings are counted
// per mjData).
//
// Sweep appends points to a results CSV (results_csv.h): it assigns ids in the order points
// are given, evaluates them with RunInOrder (parallel_runner.h) so rows are written in id
// order for any number of jobs, and on --resume takes the finished rows of an earlier run
// instead of evaluating them again (a row's key must be the key of the point of its id, else
// the file belongs to another sweep and is refused; so is a file whose metadata line, the
// options that change results, differs from this run's).
//
// Sharding: with shard i/N only points whose id % N == i are evaluated and written; the ids are
// those of the whole sweep, so `gaitspace merge` of the N files gives the unsharded file.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "controllers/subject.h"
#include "experiments/point_result.h"
#include "experiments/results_csv.h"
#include "experiments/sweep_metadata.h"
#include "experiments/weight_sampler.h"
#include "gaitspace/base/expected.h"
#include "gaitspace/gait/gait_set.h"
#include "gaitspace/physics/check.h"

namespace gaitspace::experiments {

// The gait names of a set, in its order.
std::vector<std::string> GaitNames(const gait::GaitSet& set);

// A PointResult from a check (or from a failure to blend or check: verdict kError).
PointResult ToPointResult(const WeightPoint& point, const Expected<physics::CheckResult>& check);

class BlendEvaluator {
 public:
  // `name` begins the subject's errors (the set's path). Errors: invalid options, an empty set,
  // a set whose humanoid cannot be built (controllers::Subject::FromSet).
  static Expected<BlendEvaluator> Create(gait::GaitSet set, const controllers::JudgeOptions& options,
                                         std::string name = "the gait set");

  // Blends the point's weights and judges the blend; safe to call from several threads.
  PointResult Evaluate(const WeightPoint& point) const;
  const std::vector<std::string>& gait_names() const { return names_; }
  const controllers::Subject& subject() const { return subject_; }

 private:
  explicit BlendEvaluator(controllers::Subject subject)
      : subject_(std::move(subject)), names_(subject_.GaitNames()) {}
  controllers::Subject subject_;
  std::vector<std::string> names_;
};

// Judges one point; called from several threads at once.
using PointEvaluator = std::function<PointResult(const WeightPoint&)>;

struct SweepProgress {
  int done = 0;        // points finished in this call to Run (resumed ones included)
  int total = 0;       // points in this call to Run
  int rollouts = 0;    // points evaluated since Open (not resumed)
  int resumed = 0;     // points taken from the CSV since Open
  double elapsed_s = 0;  // since Open
};

struct SweepOptions {
  std::string csv_path;
  bool resume = false;  // continue csv_path if it exists (else it must not exist)
  int jobs = 1;         // worker threads, >= 1
  SweepMetadata metadata;  // the file's first line; --resume refuses a file with other metadata
  int shard_index = 0;     // evaluate only ids with id % shard_count == shard_index
  int shard_count = 1;     // >= 1
  const std::atomic<bool>* stop = nullptr;  // set (e.g. by SIGINT) to stop taking new points
  std::function<void(const SweepProgress&)> progress;  // after each finished point (one at a time)
  bool IsValid(std::string* error) const;
};

struct SweepCounts {
  int points = 0;      // finished points (rows of the CSV)
  int rollouts = 0;    // evaluated by this process
  int resumed = 0;     // taken from an earlier run's rows
  int plausible = 0;
  int implausible = 0;
  int unstable = 0;
  int errors = 0;      // PointVerdict::kError
};

class Sweep {
 public:
  // Opens the CSV: a new file, or with `resume` an existing one read back (its header must be
  // this set's; a truncated last row is cut off). Errors name the file: it exists without
  // --resume, a header mismatch, a row that does not parse.
  static Expected<Sweep> Open(std::vector<std::string> gait_names, PointEvaluator evaluate, SweepOptions options);

  struct Outcome {
    std::vector<PointResult> results;  // one per point of this shard given, in order (fewer when stopped)
    bool stopped = false;
  };
  // Judges points (weights (num_gaits) each), the next ids in order; every finished point is a
  // row of the CSV before Run returns. Errors: a write failure, a resumed row that is not this
  // point (another sweep's file).
  Expected<Outcome> Run(const std::vector<std::vector<double>>& weights);

  // Call when done: errors if resumed rows were left that no point of this sweep matched.
  Status Finish() const;

  const SweepCounts& counts() const { return counts_; }
  double elapsed_s() const;
  int next_id() const { return next_id_; }

 private:
  Sweep(std::vector<std::string> names, PointEvaluator evaluate, SweepOptions options, ResultsCsvWriter writer);
  void Count(const PointResult& r);
  bool IsOwn(int id) const { return id % options_.shard_count == options_.shard_index; }

  std::vector<std::string> names_;
  PointEvaluator evaluate_;
  SweepOptions options_;
  ResultsCsvWriter writer_;
  std::map<int, PointResult> resumed_;  // id -> row of an earlier run, not yet matched
  int next_id_ = 0;
  SweepCounts counts_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace gaitspace::experiments
