// BVH reader: any hierarchy (one or more ROOTs), any channel subset and rotation order per
// joint, End Sites, MOTION with Frames / Frame Time.
//
// Every error is one line "NAME:LINE: what is wrong". The reader never allocates more than the
// input can justify (a declared frame count larger than the remaining text could hold is an
// error before any allocation) and never recurses, so hostile input cannot exhaust the stack.
#pragma once

#include <string>
#include <string_view>

#include "gaitspace/base/expected.h"
#include "gaitspace/base/text_file.h"
#include "gaitspace/motion/bvh_document.h"

namespace gaitspace::motion {

// Limits that keep hostile input bounded.
inline constexpr int kMaxBvhJoints = 4096;
inline constexpr long long kMaxBvhFileBytes = 1LL << 30;  // 1 GiB

// Parses BVH text; `source_name` prefixes error messages (usually the file path).
Expected<BvhDocument> ParseBvh(std::string_view text, std::string_view source_name);

// Reads and parses a file.
Expected<BvhDocument> ReadBvhFile(const std::string& path);

}  // namespace gaitspace::motion
