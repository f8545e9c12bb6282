#include "experiments/limit_search.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace gaitspace::experiments {

std::vector<double> Ray::At(double t) const {
  std::vector<double> w(origin.size());
  for (size_t i = 0; i < w.size(); ++i) w[i] = origin[i] + t * direction[i] + 0.0;
  return w;
}

bool LimitSearchOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(max_t > 0) || !std::isfinite(max_t)) return fail("limit search: max_t must be positive");
  if (!(bracket_step > 0) || !std::isfinite(bracket_step)) return fail("limit search: bracket_step must be positive");
  if (!(tolerance > 0) || !std::isfinite(tolerance)) return fail("limit search: tolerance must be positive");
  if (max_t / bracket_step > 1e6 || bracket_step / tolerance > 1e12) return fail("limit search: too many steps");
  return true;
}

const char* LimitKindName(LimitKind kind) {
  switch (kind) {
    case LimitKind::kFound:
      return "found";
    case LimitKind::kPlausibleThroughout:
      return "not found within range";
    case LimitKind::kImplausibleAtOrigin:
      return "implausible at the origin";
    case LimitKind::kStopped:
      return "stopped";
  }
  return "?";
}

namespace {

// One ray's search as a state machine: Next() proposes a t, Tell() gives its answer.
class RaySearch {
 public:
  explicit RaySearch(const LimitSearchOptions& o) : o_(o) {}

  bool done() const { return done_; }
  const RayLimit& result() const { return out_; }

  double Next() const {
    if (out_.t.empty()) return 0.0;
    if (!bracketed_) return std::min((step_ + 1) * o_.bracket_step, o_.max_t);
    return 0.5 * (lo_ + hi_);
  }

  void Tell(double t, bool plausible) {
    out_.t.push_back(t);
    out_.plausible.push_back(plausible);
    if (out_.t.size() == 1) {
      if (!plausible) Finish(LimitKind::kImplausibleAtOrigin, 0, 0);
      lo_ = 0;
      return;
    }
    if (!bracketed_) {
      ++step_;
      if (plausible) {
        lo_ = t;
        if (t >= o_.max_t) Finish(LimitKind::kPlausibleThroughout, t, 0);
        return;
      }
      hi_ = t;
      bracketed_ = true;
    } else if (plausible) {
      lo_ = t;
    } else {
      hi_ = t;
    }
    if (hi_ - lo_ <= o_.tolerance) Finish(LimitKind::kFound, lo_, hi_);
  }

 private:
  void Finish(LimitKind kind, double lo, double hi) {
    out_.kind = kind;
    out_.last_plausible_t = lo;
    out_.first_implausible_t = hi;
    done_ = true;
  }

  LimitSearchOptions o_;
  RayLimit out_;
  bool done_ = false;
  bool bracketed_ = false;
  int step_ = 0;  // bracketing steps taken
  double lo_ = 0, hi_ = 0;
};

}  // namespace

LimitSearchResult SearchLimits(const std::vector<Ray>& rays, const LimitSearchOptions& options,
                               const BatchEvaluator& evaluate) {
  assert(options.IsValid(nullptr));
  std::vector<RaySearch> searches(rays.size(), RaySearch(options));
  std::map<std::vector<double>, bool> cache;  // exact weights -> plausible
  LimitSearchResult out;
  while (true) {
    std::vector<std::vector<double>> batch;
    std::vector<double> asked(rays.size());
    for (size_t r = 0; r < rays.size(); ++r) {
      if (searches[r].done()) continue;
      asked[r] = searches[r].Next();
      std::vector<double> w = rays[r].At(asked[r]);
      assert(w.size() == rays.front().origin.size());
      if (cache.count(w) == 0 && std::find(batch.begin(), batch.end(), w) == batch.end()) batch.push_back(std::move(w));
    }
    bool any = false;
    for (const RaySearch& s : searches) any = any || !s.done();
    if (!any) break;
    if (!batch.empty()) {
      std::optional<std::vector<bool>> answers = evaluate(batch);
      if (!answers) {
        out.stopped = true;
        break;
      }
      assert(answers->size() == batch.size());
      for (size_t i = 0; i < batch.size(); ++i) cache[batch[i]] = (*answers)[i];
      out.evaluations += static_cast<int>(batch.size());
      ++out.rounds;
    }
    for (size_t r = 0; r < rays.size(); ++r) {
      if (!searches[r].done()) searches[r].Tell(asked[r], cache.at(rays[r].At(asked[r])));
    }
  }
  for (const RaySearch& s : searches) out.rays.push_back(s.result());
  return out;
}

}  // namespace gaitspace::experiments

namespace gaitspace::experiments {

std::vector<Ray> LimitRays(const std::vector<std::string>& gait_names, int origin_gait) {
  assert(origin_gait >= -1 && origin_gait < static_cast<int>(gait_names.size()));
  const size_t n = gait_names.size();
  std::vector<double> origin(n, 0.0);
  if (origin_gait >= 0) origin[static_cast<size_t>(origin_gait)] = 1.0;
  std::vector<Ray> rays;
  for (size_t g = 0; g < n; ++g) {
    if (static_cast<int>(g) == origin_gait) continue;
    for (const double sign : {1.0, -1.0}) {
      Ray r;
      r.name = (sign > 0 ? "+" : "-") + gait_names[g];
      r.origin = origin;
      r.direction.assign(n, 0.0);
      r.direction[g] = sign;
      if (origin_gait >= 0) r.direction[static_cast<size_t>(origin_gait)] = -sign;
      rays.push_back(std::move(r));
    }
  }
  return rays;
}

}  // namespace gaitspace::experiments
