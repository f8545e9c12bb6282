// Body-segment table: segment mass fractions and joint torque limits of an adult human, the
// numbers the humanoid builder (humanoid.h) scales to a total body mass. models/segment_table.md
// holds the same table with its sources; tests check the two agree in their sums.
//
// Mass fractions: de Leva P. (1996), "Adjustments to Zatsiorsky-Seluyanov's segment inertia
// parameters", J. Biomech. 29(9):1223-1230, Table 4, males (% of body mass). The head segment
// includes the neck (vertex to cervicale); the trunk is split into its upper (cervicale to
// xiphion), middle (xiphion to omphalion) and lower (omphalion to the hip joints) parts; the
// foot includes the toes.
//
// Torque limits: maximal voluntary (isometric) joint torque of healthy adult men, in N m per
// kg of body mass, per joint class, the stronger direction of the joint's main exertion, rounded:
//  - knee 3.0: Sarabon, Kozinc & Perman (2021), "Establishing reference values for isometric
//    knee extension and flexion strength", Front. Physiol. 12:767941 (meta-analysis, adult men,
//    mid-range knee angle: extension 2.92-3.45 N m/kg, 95% CI);
//  - hip 3.0, ankle 2.0: Anderson, Madigan & Nussbaum (2007), "Maximum voluntary joint torque as
//    a function of joint angle and angular velocity", J. Biomech. 40(14):3105-3113 (isometric
//    hip extension and ankle plantar flexion of young men);
//  - shoulder 1.0, elbow 0.9, wrist 0.2: Harbo, Brincks & Andersen (2012), "Maximal isokinetic
//    and isometric muscle strength of major muscle groups related to age, body mass, height,
//    and sex in 178 healthy subjects", Eur. J. Appl. Physiol. 112:267-275 (isometric shoulder
//    flexion/abduction, elbow flexion, wrist flexion of men);
//  - trunk 3.0 (trunk extension), neck 0.5 (neck extension), toe 0.3 (toe flexion): same order
//    of magnitude as the dynamometry literature; no single table covers them. These three are
//    our rounded choices, not measured values.
// Root dofs (the free joint) are unactuated: their limit is 0.
#pragma once

#include <array>
#include <string_view>

namespace gaitspace::physics {

// A body segment of the de Leva table.
enum class SegmentClass : unsigned char {
  kLowerTrunk, kMiddleTrunk, kUpperTrunk, kHead, kUpperArm, kForearm, kHand, kThigh, kShank, kFoot
};
inline constexpr int kNumSegmentClasses = 10;

// What a joint moves, for its torque limit.
enum class JointClass : unsigned char {
  kRoot, kTrunk, kNeck, kShoulder, kElbow, kWrist, kHip, kKnee, kAnkle, kToe
};
inline constexpr int kNumJointClasses = 10;

std::string_view SegmentClassName(SegmentClass c);  // "lower_trunk", ..., "foot"
std::string_view JointClassName(JointClass c);      // "root", "trunk", ..., "toe"

// Fraction of body mass of ONE segment of this class (each limb segment exists twice, left and
// right); the fractions of the 16 segments of a body sum to 1.
double SegmentMassFraction(SegmentClass c);
// How many segments of the class a body has: 2 for limb segments, 1 for trunk parts and head.
int SegmentCount(SegmentClass c);
// Maximal joint torque per kg of body mass, N m/kg (0 for kRoot).
double TorqueLimitPerKg(JointClass c);

}  // namespace gaitspace::physics
