#include "gaitspace/motion/conventions.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <string>

#include "gaitspace/motion/body_measures.h"

namespace gaitspace::motion {

namespace {

constexpr double kReferenceStature = 1.7;  // metres
constexpr std::array<LengthUnit, 5> kUnits = {LengthUnit::kMetre, LengthUnit::kCentimetre,
                                              LengthUnit::kMillimetre, LengthUnit::kInch, LengthUnit::kCmu};

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

double MetresPerUnit(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre: return 1.0;
    case LengthUnit::kCentimetre: return 0.01;
    case LengthUnit::kMillimetre: return 0.001;
    case LengthUnit::kInch: return 0.0254;
    case LengthUnit::kCmu: return 0.0254 / 0.45;
  }
  return 1.0;
}

std::string_view LengthUnitName(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre: return "m";
    case LengthUnit::kCentimetre: return "cm";
    case LengthUnit::kMillimetre: return "mm";
    case LengthUnit::kInch: return "inch";
    case LengthUnit::kCmu: return "cmu";
  }
  return "?";
}

std::string_view UpAxisName(UpAxis up) { return up == UpAxis::kY ? "y" : "z"; }

bool ParseLengthUnit(std::string_view name, LengthUnit* unit) {
  const std::string n = Lower(name);
  for (LengthUnit u : kUnits) {
    if (n == LengthUnitName(u)) {
      *unit = u;
      return true;
    }
  }
  if (n == "in") {
    *unit = LengthUnit::kInch;
    return true;
  }
  return false;
}

bool ParseUpAxis(std::string_view name, UpAxis* up) {
  const std::string n = Lower(name);
  if (n == "y") *up = UpAxis::kY;
  else if (n == "z") *up = UpAxis::kZ;
  else return false;
  return true;
}

Eigen::Isometry3d WorldFromSource(UpAxis up) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (up == UpAxis::kY) {
    X.linear() << 1, 0, 0,  //
        0, 0, -1,           //
        0, 1, 0;
  }
  return X;
}

Conventions DetectConventions(const BvhDocument& doc, const ConventionOptions& options) {
  Conventions c;
  if (options.up) {
    c.up = *options.up;
  } else {
    c.up_detected = true;
    const double spread_y = MeasureBody(doc, WorldFromSource(UpAxis::kY), 64).vertical_spread;
    const double spread_z = MeasureBody(doc, WorldFromSource(UpAxis::kZ), 64).vertical_spread;
    c.up = spread_z > spread_y ? UpAxis::kZ : UpAxis::kY;
  }
  if (options.unit) {
    c.unit = *options.unit;
  } else {
    c.unit_detected = true;
    const double height = MeasureBody(doc, WorldFromSource(c.up)).standing_height;
    double best = INFINITY;
    for (LengthUnit u : kUnits) {
      const double miss = std::abs(std::log(std::max(height, 1e-12) * MetresPerUnit(u) / kReferenceStature));
      if (miss < best) {
        best = miss;
        c.unit = u;
      }
    }
  }
  return c;
}

}  // namespace gaitspace::motion
