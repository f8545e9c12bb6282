#include "gaitspace/render/plausible_blends.h"

#include <cmath>
#include <cstdio>
#include <random>

#include "gaitspace/physics/check.h"

namespace gaitspace::render {

bool PlausibleBlendOptions::IsValid(std::string* error) const {
  if (count < 1 || tries < count || tries > 10000) {
    *error = "crowd: wanted " + std::to_string(count) + " plausible blends of " + std::to_string(tries) +
             " tries; need 1 <= count <= tries <= 10000";
  } else if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi)) {
    *error = "crowd: the weight range must be finite with lo <= hi";
  } else {
    return true;
  }
  return false;
}

Expected<PlausibleBlends> FindPlausibleBlends(const controllers::Subject& subject, const PlausibleBlendOptions& options,
                                              const std::function<void(int tried, int found)>& progress) {
  std::string why;
  if (!options.IsValid(&why)) return Error{why};
  if (!subject.set()) return Error{subject.name() + ": a crowd needs a gait set (a clip has no blends)"};
  const size_t g = subject.set()->gaits.size();
  std::mt19937_64 engine(options.seed);
  std::uniform_real_distribution<double> u(options.lo, options.hi);
  PlausibleBlends out;
  std::string last;
  while (out.tried < options.tries && static_cast<int>(out.weights.size()) < options.count) {
    std::vector<double> w(g, 0.0);  // the average first
    if (out.tried > 0) {
      for (double& x : w) x = u(engine);
    }
    Expected<physics::CheckResult> r = subject.Check(w);
    ++out.tried;
    if (!r) {
      // A blend that is not a walk (e.g. a negative stride frequency) is not plausible.
      last = r.error();
    } else {
      last = std::string(physics::VerdictName(r->verdict.kind));
      if (r->verdict.plausible()) out.weights.push_back(std::move(w));
    }
    if (progress) progress(out.tried, static_cast<int>(out.weights.size()));
  }
  if (out.weights.empty()) {
    return Error{subject.name() + ": no plausible blend in " + std::to_string(out.tried) + " tries (the last: " + last +
                 ")"};
  }
  return out;
}

Expected<CrowdWalk> PlausibleCrowd(const controllers::Subject& subject, int characters,
                                   const PlausibleBlendOptions& options, const std::string& who, int* tried) {
  if (!subject.set()) return Error{subject.name() + ": --crowd needs a gait set (a clip has no blends)"};
  Expected<PlausibleBlends> blends = FindPlausibleBlends(subject, options, [&](int judged, int found) {
    std::fprintf(stderr, "gaitspace: %s: crowd: judged %d of at most %d blends, %d plausible\n", who.c_str(), judged,
                 options.tries, found);
  });
  if (!blends) return std::move(blends).take_error();
  *tried = blends->tried;
  CrowdWalkOptions co;
  co.characters = characters;
  co.floor_z_m = subject.humanoid().floor_height_m;
  co.beside_m = 1.0;
  Expected<CrowdWalk> walk = CrowdWalk::Create(*subject.set(), blends->weights, co);
  if (!walk) return Error{subject.name() + ": " + walk.error()};
  return walk;
}

}  // namespace gaitspace::render
