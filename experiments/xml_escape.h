// Text for XML and SVG (the plots, the JUnit report): the five markup characters as entities,
// and the control characters XML 1.0 forbids (all below 0x20 but tab, newline, return) dropped.
#pragma once

#include <string>
#include <string_view>

namespace gaitspace::experiments {

std::string XmlEscape(std::string_view text);

}  // namespace gaitspace::experiments
