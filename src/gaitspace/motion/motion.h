// Motion: a skeleton and clip in gaitspace's internal conventions (DESIGN §2): lengths in
// metres, angles in radians, and a source-to-world transform X_WS that stands the source's up
// axis along world Z. Root channels stay in the source frame, so Denormalize restores the file
// exactly (up to 12-digit formatting).
#pragma once

#include <string>

#include "gaitspace/base/expected.h"
#include "gaitspace/motion/bvh_document.h"
#include "gaitspace/motion/conventions.h"

namespace gaitspace::motion {

struct Motion {
  Skeleton skeleton;     // offsets in metres
  Clip clip;             // positions in metres, rotations in radians
  Conventions source;    // what the file used
  Eigen::Isometry3d X_WS() const { return WorldFromSource(source.up); }
};

// Converts a document as read into a Motion: rotations to radians, conventions detected
// (or taken from `options`), lengths to metres.
Motion Normalize(BvhDocument doc, const ConventionOptions& options = {});

// Converts back to the source's unit and degrees, ready for FormatBvh.
BvhDocument Denormalize(const Motion& motion);

// Converts a motion to other source conventions (unit and up axis). Changing the up axis
// rotates the roots' position and orientation channels; it needs every root to carry all three
// rotation channels and either all three position channels or none, else an error.
Expected<Motion> ConvertConventions(const Motion& motion, const Conventions& target);

// Read a file and normalise; write a motion in its source conventions.
Expected<Motion> ReadMotion(const std::string& path, const ConventionOptions& options = {});
Status WriteMotion(const std::string& path, const Motion& motion);

}  // namespace gaitspace::motion
