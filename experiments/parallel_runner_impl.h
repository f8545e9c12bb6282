// The template body of parallel_runner.h.
#pragma once

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

namespace gaitspace::experiments {

template <class Result>
int RunInOrder(const ParallelRun<Result>& run) {
  std::atomic<int> next{0};
  std::mutex mu;
  std::map<int, Result> waiting;  // finished, not yet delivered (guarded by mu)
  int delivered = 0;              // guarded by mu
  std::atomic<bool> halted{false};  // a delivery returned false (set under mu)
  auto stopped = [&] {
    return halted.load(std::memory_order_relaxed) || (run.stop != nullptr && run.stop->load(std::memory_order_relaxed));
  };
  auto work = [&] {
    while (!stopped()) {
      const int i = next.fetch_add(1);
      if (i >= run.count) break;
      Result r = run.evaluate(i);
      std::lock_guard<std::mutex> lock(mu);
      waiting.emplace(i, std::move(r));
      for (auto it = waiting.begin(); !halted && it != waiting.end() && it->first == delivered; it = waiting.erase(it)) {
        if (!run.deliver(it->first, std::move(it->second))) halted = true;
        ++delivered;
      }
    }
  };
  const int threads = std::max(1, std::min(run.jobs, run.count));
  if (threads == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work);
    for (std::thread& t : pool) t.join();
  }
  return delivered;
}

}  // namespace gaitspace::experiments
