#include "gaitspace/physics/segment_table.h"

namespace gaitspace::physics {

namespace {

struct SegmentRow {
  std::string_view name;
  double fraction;  // of body mass, one segment (de Leva 1996, Table 4, males)
  int count;
};
constexpr std::array<SegmentRow, kNumSegmentClasses> kSegments = {{
    {"lower_trunk", 0.1117, 1},
    {"middle_trunk", 0.1633, 1},
    {"upper_trunk", 0.1596, 1},
    {"head", 0.0694, 1},
    {"upper_arm", 0.0271, 2},
    {"forearm", 0.0162, 2},
    {"hand", 0.0061, 2},
    {"thigh", 0.1416, 2},
    {"shank", 0.0433, 2},
    {"foot", 0.0137, 2},
}};

struct JointRow {
  std::string_view name;
  double nm_per_kg;  // sources in the header
};
constexpr std::array<JointRow, kNumJointClasses> kJoints = {{
    {"root", 0.0},
    {"trunk", 3.0},
    {"neck", 0.5},
    {"shoulder", 1.0},
    {"elbow", 0.9},
    {"wrist", 0.2},
    {"hip", 3.0},
    {"knee", 3.0},
    {"ankle", 2.0},
    {"toe", 0.3},
}};

}  // namespace

std::string_view SegmentClassName(SegmentClass c) { return kSegments[static_cast<size_t>(c)].name; }
std::string_view JointClassName(JointClass c) { return kJoints[static_cast<size_t>(c)].name; }
double SegmentMassFraction(SegmentClass c) { return kSegments[static_cast<size_t>(c)].fraction; }
int SegmentCount(SegmentClass c) { return kSegments[static_cast<size_t>(c)].count; }
double TorqueLimitPerKg(JointClass c) { return kJoints[static_cast<size_t>(c)].nm_per_kg; }

}  // namespace gaitspace::physics
