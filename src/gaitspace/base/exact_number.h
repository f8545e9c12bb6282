// Numbers as text that reads back to the same double, bit for bit.
//
// A sweep's CSV and its point keys must survive write -> read -> write unchanged, so that a
// resumed run's file equals an uninterrupted one byte for byte and a resumed point is found by
// its exact weights. FormatExact prints the shortest decimal that parses back to the same value
// (std::to_chars, round-trip exact like %.17g but without noise digits: 0.1, not
// 0.10000000000000001); "nan", "inf" and "-inf" for non-finite values.
#pragma once

#include <string>
#include <string_view>

namespace gaitspace::base {

std::string FormatExact(double value);
// Parses the whole of `text` (FormatExact's output or any decimal / exponent form); false if
// anything is left over or it is not a number.
bool ParseExact(std::string_view text, double* value);

}  // namespace gaitspace::base
