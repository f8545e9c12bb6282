// Text for XML, SVG and HTML (the humanoid's MJCF names, plots, the JUnit and HTML reports): the
// five markup characters as entities, and the control characters XML 1.0 forbids (all below
// 0x20 but tab, newline, return) dropped.
#pragma once

#include <string>
#include <string_view>

namespace gaitspace::base {

std::string XmlEscape(std::string_view text);

}  // namespace gaitspace::base
