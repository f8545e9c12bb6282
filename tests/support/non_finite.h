// Non-finite inputs for the tests that check they are refused (NaN, infinity), in namespace
// gaitspace so that every floor's tests see them unqualified.
#pragma once

#include <limits>

namespace gaitspace {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace gaitspace
