// Runs `count` independent jobs on N threads and hands their results over in index order.
//
// Why in order: a sweep's CSV must be the same bytes for any --jobs, and after a kill it must
// be a prefix of the full run so that --resume can continue it. So a finished result waits in
// memory until every earlier one has been delivered (at most jobs - 1 wait at a time, since
// workers take indices in order); `deliver` runs under one lock, one call at a time, on whichever
// worker completed the prefix. Workers check `stop` before taking an index: once it is set,
// the jobs already taken finish and are delivered, so what was delivered is always a prefix.
#pragma once

#include <atomic>
#include <functional>

namespace gaitspace::experiments {

template <class Result>
struct ParallelRun {
  int count = 0;
  int jobs = 1;                               // threads, >= 1 (1 runs on the calling thread)
  std::function<Result(int index)> evaluate;  // must be safe to call from several threads at once
  // In index order, one at a time. Returning false stops the run as `stop` does, and nothing
  // after that result is delivered (e.g. it could not be saved: the disk is full).
  std::function<bool(int index, Result&& result)> deliver;
  const std::atomic<bool>* stop = nullptr;    // optional
};

// Returns how many results were delivered (count unless stopped), counting one whose
// delivery returned false.
template <class Result>
int RunInOrder(const ParallelRun<Result>& run);

}  // namespace gaitspace::experiments

#include "experiments/parallel_runner_impl.h"
