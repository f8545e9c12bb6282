// kinematic_metrics.h on references with known answers: a body standing still, dragged along
// the floor at a known speed, held at a known height, pushed into the floor.
#include "gaitspace/physics/kinematic_metrics.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "physics_fixtures.h"

namespace gaitspace::physics {
namespace {

using ::testing::HasSubstr;

TEST(KinematicMetricsTest, OptionsRejectABadBand) {
  for (double bad : {0.0, -0.01, 0.2, std::nan("")}) {
    KinematicOptions o;
    o.contact_band_m = bad;
    std::string e;
    EXPECT_FALSE(o.IsValid(&e)) << bad;
    EXPECT_THAT(e, HasSubstr("contact_band_m"));
  }
  EXPECT_TRUE(KinematicOptions().IsValid(nullptr));
}

TEST(KinematicMetricsTest, StandingFeetAreFlatOnTheFloor) {
  const motion::Motion stand = testing::StandingWalker();
  testing::Built b = testing::BuildOrDie(stand);
  MjDataPtr d(mj_makeData(b.model.get()));
  Reference r = testing::HeldReference(b.humanoid, b.model.get(), stand, 1.0, Eigen::Vector3d(0.5, 0, 0));
  const MetricSet s = KinematicMetrics(b.humanoid, b.model.get(), d.get(), r);
  EXPECT_NEAR(*s.Get("penetration_m"), 0.0, 1e-9);
  EXPECT_NEAR(*s.Get("float_m"), 0.0, 1e-9);
  EXPECT_EQ(*s.Get("airborne_frac"), 0.0);
  testing::ExpectNoWarnings(d.get());
}

// The standing body slid along +X at 0.5 m/s: every sole point is on the floor and travels as
// far as the body, so skate is exactly 1 m per metre walked.
TEST(KinematicMetricsTest, DraggedFeetSkateOneMetrePerMetre) {
  const motion::Motion stand = testing::StandingWalker();
  testing::Built b = testing::BuildOrDie(stand);
  MjDataPtr d(mj_makeData(b.model.get()));
  for (const Eigen::Vector3d& v : {Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0.3, -0.4, 0)}) {
    const Reference r = testing::HeldReference(b.humanoid, b.model.get(), stand, 1.0, v);
    const MetricSet s = KinematicMetrics(b.humanoid, b.model.get(), d.get(), r);
    EXPECT_NEAR(*s.Get("skate_m_per_m"), 1.0, 1e-9);
  }
}

// Held 7 cm up: the lowest point floats 7 cm, no frame touches; pushed 4 cm down: 4 cm deep.
TEST(KinematicMetricsTest, HeldHighFloatsAndPushedDownPenetrates) {
  const motion::Motion stand = testing::StandingWalker();
  testing::Built b = testing::BuildOrDie(stand);
  MjDataPtr d(mj_makeData(b.model.get()));
  Reference r = testing::HeldReference(b.humanoid, b.model.get(), stand, 0.5);
  r.speed_mps = 1.0;  // a nominal walking speed, so that skate is defined
  Reference up = r, down = r;
  up.qpos.row(2).array() += 0.07;
  down.qpos.row(2).array() -= 0.04;
  const MetricSet su = KinematicMetrics(b.humanoid, b.model.get(), d.get(), up);
  EXPECT_NEAR(*su.Get("float_m"), 0.07, 1e-9);
  EXPECT_EQ(*su.Get("airborne_frac"), 1.0);
  EXPECT_EQ(*su.Get("penetration_m"), 0.0);
  EXPECT_EQ(*su.Get("skate_m_per_m"), 0.0);
  const MetricSet sd = KinematicMetrics(b.humanoid, b.model.get(), d.get(), down);
  EXPECT_NEAR(*sd.Get("penetration_m"), 0.04, 1e-9);
  EXPECT_NEAR(*sd.Get("float_m"), -0.04, 1e-9);
  EXPECT_EQ(*sd.Get("airborne_frac"), 0.0);
}

}  // namespace
}  // namespace gaitspace::physics
