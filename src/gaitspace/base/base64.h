// Base64 (RFC 4648, with padding) for the report's inline images (data: URLs).
#pragma once

#include <span>
#include <string>

namespace gaitspace::base {

std::string Base64Encode(std::span<const unsigned char> bytes);

}  // namespace gaitspace::base
