#include "verdict_worker.h"

#include "gaitspace/physics/check.h"

namespace gaitspace::viewer {

namespace {

VerdictView Judge(const controllers::Subject& input, const std::vector<double>& weights) {
  VerdictView v;
  v.weights = weights;
  Expected<physics::CheckResult> r = input.Check(weights);
  if (!r) {
    v.error = input.name() + ": " + r.error();
    return v;
  }
  v.ok = true;
  v.verdict = std::string(physics::VerdictName(r->verdict.kind));
  v.plausible = r->verdict.plausible();
  v.reasons = r->verdict.reasons;
  for (const auto& [name, value] : r->metrics.Values()) v.metrics.emplace_back(name, value);
  return v;
}

}  // namespace

VerdictWorker::VerdictWorker(const controllers::Subject& input) : input_(input), thread_([this] { Loop(); }) {}

VerdictWorker::~VerdictWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void VerdictWorker::Request(const std::vector<double>& weights) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = weights;
    requested_at_ = std::chrono::steady_clock::now();
  }
  cv_.notify_all();
}

std::optional<VerdictView> VerdictWorker::Latest(bool* busy) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (busy) *busy = running_ || pending_.has_value();
  return latest_;
}

bool VerdictWorker::WaitIdle(double timeout_s) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                      [this] { return !running_ && !pending_.has_value(); });
}

void VerdictWorker::Loop() {
  const auto debounce = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(kDebounceS));
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    cv_.wait(lock, [this] { return quit_ || pending_.has_value(); });
    if (quit_) return;
    // Debounce: wait until the newest request is kDebounceS old.
    while (!quit_ && pending_ && std::chrono::steady_clock::now() < requested_at_ + debounce) {
      cv_.wait_until(lock, requested_at_ + debounce);
    }
    if (quit_) return;
    if (!pending_) continue;
    const std::vector<double> weights = *pending_;
    pending_.reset();
    running_ = true;
    lock.unlock();
    VerdictView v = Judge(input_, weights);
    lock.lock();
    running_ = false;
    latest_ = std::move(v);
    cv_.notify_all();
  }
}

}  // namespace gaitspace::viewer
