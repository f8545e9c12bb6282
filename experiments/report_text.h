// Text helpers shared by the markdown and HTML reports (experiment_report.h, html_report.h).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace gaitspace::experiments {

// One number through a printf format ("%.3f").
inline std::string FormatNumber(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);  // NOLINT: the formats are literals of the callers
  return buf;
}

inline std::string Join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string s;
  for (size_t i = 0; i < parts.size(); ++i) s += (i == 0 ? "" : sep) + parts[i];
  return s;
}

}  // namespace gaitspace::experiments
