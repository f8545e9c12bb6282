// Source conventions of a BVH file: its length unit and up axis, detected by a stated rule or
// given by the user (--units / --up).
//
// Detection rule (DetectConventions):
//  - Up axis: the axis (Y or Z) along which the joints' spread within a frame is largest,
//    median over frames. A walking or standing body is taller than it is deep or wide.
//  - Unit: the candidate unit that makes the estimated standing height (body_measures.h)
//    closest to 1.7 m in ratio. Candidates: m, cm, mm, inch, and the CMU unit (1/0.45 inch,
//    the "length 0.45" of the CMU ASF files, as in their common BVH conversions).
#pragma once

#include <optional>
#include <string_view>

#include <Eigen/Geometry>

#include "gaitspace/base/expected.h"
#include "gaitspace/motion/bvh_document.h"

namespace gaitspace::motion {

enum class LengthUnit { kMetre, kCentimetre, kMillimetre, kInch, kCmu };
enum class UpAxis { kY, kZ };

double MetresPerUnit(LengthUnit unit);
std::string_view LengthUnitName(LengthUnit unit);  // "m", "cm", "mm", "inch", "cmu"
std::string_view UpAxisName(UpAxis up);            // "y", "z"
// Accept the names above (case-insensitive); false if unknown.
bool ParseLengthUnit(std::string_view name, LengthUnit* unit);
bool ParseUpAxis(std::string_view name, UpAxis* up);

struct Conventions {
  LengthUnit unit = LengthUnit::kMetre;
  UpAxis up = UpAxis::kZ;
  bool unit_detected = false;  // false when the user gave it
  bool up_detected = false;
};

// Overrides; unset fields are detected.
struct ConventionOptions {
  std::optional<LengthUnit> unit;
  std::optional<UpAxis> up;
};

// Rotation of the source frame into gaitspace's world (Z up): identity for Z up; for Y up,
// (x, y, z) -> (x, -z, y).
Eigen::Isometry3d WorldFromSource(UpAxis up);

// Detects the conventions of a document whose lengths are in file units and whose rotation
// channels have been converted to radians (Normalize does that first).
Conventions DetectConventions(const BvhDocument& doc, const ConventionOptions& options);

}  // namespace gaitspace::motion
