// Whole text files in and out: read with a size bound (a user's file must not allocate the
// machine away), written atomically (a temporary beside the target, renamed into place), so a
// crash never leaves half a file. Errors name the file.
#pragma once

#include <string>

#include "gaitspace/base/expected.h"

namespace gaitspace::base {

// The whole file; errors: it cannot be opened or read, or holds more than `max_bytes`.
Expected<std::string> ReadTextFile(const std::string& path, long long max_bytes);

// Writes `text` to `path` atomically (PATH.tmp, then renamed).
Status WriteTextFile(const std::string& path, const std::string& text);

}  // namespace gaitspace::base
