// VerdictWorker: the physics check (controllers::Subject::Check with the default
// options of `gaitspace check`) of the current weights on a background thread, debounced: a request
// replaces any pending one and runs once no newer request came for kDebounceS, so dragging a
// slider does not queue a check per frame. The result of the newest finished check is kept.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "controllers/subject.h"

namespace gaitspace::viewer {

struct VerdictView {
  std::vector<double> weights;  // the weights it judged
  bool ok = false;              // false: the check failed (error holds why)
  std::string error;
  std::string verdict;          // physics::VerdictName
  bool plausible = false;
  std::vector<std::string> reasons;
  std::vector<std::pair<std::string, double>> metrics;  // (name, value) in AllMetrics order
};

class VerdictWorker {
 public:
  explicit VerdictWorker(const controllers::Subject& input);
  ~VerdictWorker();
  VerdictWorker(const VerdictWorker&) = delete;
  VerdictWorker& operator=(const VerdictWorker&) = delete;

  void Request(const std::vector<double>& weights);
  // The newest result, if any; `busy` whether a check is pending or running.
  std::optional<VerdictView> Latest(bool* busy) const;
  // Blocks until no check is pending or running (for --screenshot runs); false on timeout.
  bool WaitIdle(double timeout_s) const;

  static constexpr double kDebounceS = 0.4;

 private:
  void Loop();

  const controllers::Subject& input_;
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::optional<std::vector<double>> pending_;
  std::chrono::steady_clock::time_point requested_at_;
  bool running_ = false;
  bool quit_ = false;
  std::optional<VerdictView> latest_;
  std::thread thread_;
};

}  // namespace gaitspace::viewer
