// BVH writer. Numbers are written with 12 significant digits, so read -> write -> read
// returns the same values to ~1e-12 relative;
// the frame time is written in its shortest exact form.
#pragma once

#include <string>

#include "gaitspace/base/expected.h"
#include "gaitspace/base/text_file.h"
#include "gaitspace/motion/bvh_document.h"

namespace gaitspace::motion {

std::string FormatBvh(const BvhDocument& doc);

// Writes atomically (temporary file, then rename) so a crash never leaves half a file.
Status WriteBvhFile(const std::string& path, const BvhDocument& doc);

}  // namespace gaitspace::motion
