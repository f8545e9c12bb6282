// FindPlausibleBlends: random blends of a gait set that the physics check passes, for a crowd of
// "random plausible walkers" (the viewer's and the renderer's --crowd). Candidates are the
// average gait first, then weights drawn uniformly in [lo, hi] per gait (fixed seed); each is
// judged by Subject::Check with the subject's options (as `gaitspace check` with the same
// flags), until `count` are plausible or `tries` were judged. Deterministic for the same
// subject and options.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "controllers/subject.h"
#include "gaitspace/base/expected.h"
#include "gaitspace/render/crowd_walk.h"

namespace gaitspace::render {

struct PlausibleBlendOptions {
  int count = 4;     // plausible blends wanted, >= 1
  int tries = 12;    // candidates judged at most, >= count
  double lo = -0.5;  // each weight uniform in [lo, hi]
  double hi = 1.5;
  unsigned seed = 1;
  bool IsValid(std::string* error) const;
};

struct PlausibleBlends {
  std::vector<std::vector<double>> weights;  // the plausible ones found, in the order judged
  int tried = 0;
};

// After each candidate: progress(tried, found). Errors: invalid options, a clip subject (no
// weights), no plausible candidate in `tries` (the message says how many were judged and the
// last verdict), a check that fails.
Expected<PlausibleBlends> FindPlausibleBlends(const controllers::Subject& subject, const PlausibleBlendOptions& options,
                                              const std::function<void(int tried, int found)>& progress = {});

// The crowd of `render --crowd` and the viewer's: `characters` walkers on the plausible blends
// found for `subject` (a set), beside its humanoid (1 m to its right) on its floor. Progress
// lines on stderr begin "gaitspace: <who>: crowd: ". *tried: the candidates judged. Errors
// begin with the subject's name: a clip, no plausible blend, a crowd that cannot be made.
Expected<CrowdWalk> PlausibleCrowd(const controllers::Subject& subject, int characters,
                                   const PlausibleBlendOptions& options, const std::string& who, int* tried);

}  // namespace gaitspace::render
