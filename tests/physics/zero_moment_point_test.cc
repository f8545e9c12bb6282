// zero_moment_point.h on the walker's humanoid: at rest the dynamic ZMP is the centre of mass
// below it whatever the root's orientation (which catches a torque read in the wrong frame);
// under a uniform horizontal acceleration a it moves back by z_com a / g (the cart-table
// model's exact case: no angular momentum); a free fall has none. The contact centre of
// pressure of a box resting on the floor is the box's centre.
#include "gaitspace/physics/zero_moment_point.h"

#include <cstring>
#include <memory>

#include <gtest/gtest.h>

#include "gaitspace/motion/procedural_walker.h"
#include "gaitspace/physics/check.h"
#include "gaitspace/physics/humanoid.h"
#include "walks.h"

namespace gaitspace::physics {
namespace {

class DynamicZmpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Expected<motion::WalkStyle> style = motion::WalkStyleByName("normal");
    ASSERT_TRUE(style.ok());
    const motion::Motion walk = gaitspace::testing::Walk(*style, 4, 30);
    Expected<physics::Humanoid> h = physics::BuildClipHumanoid(walk, {});
    ASSERT_TRUE(h.ok()) << h.error();
    humanoid_ = std::make_unique<physics::Humanoid>(std::move(h).value());
    Expected<physics::MjModelPtr> m = physics::LoadModel(*humanoid_);
    ASSERT_TRUE(m.ok()) << m.error();
    m_ = std::move(m).value();
    d_.reset(mj_makeData(m_.get()));
    mju_copy(d_->qpos, m_->qpos0, m_->nq);
    d_->qpos[2] += 1.0;  // root well above the floor: the formula must not care
    mju_zero(d_->qvel, m_->nv);
    mju_zero(d_->qacc, m_->nv);
  }
  Eigen::Vector3d Com() {
    mj_kinematics(m_.get(), d_.get());
    mj_comPos(m_.get(), d_.get());
    return Eigen::Map<const Eigen::Vector3d>(d_->subtree_com + 3 * m_->jnt_bodyid[0]);
  }
  std::unique_ptr<physics::Humanoid> humanoid_;
  physics::MjModelPtr m_;
  physics::MjDataPtr d_;
};

TEST_F(DynamicZmpTest, AtRestItIsTheCentreOfMassWhateverTheRootOrientation) {
  const double floor_z = humanoid_->floor_height_m;
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0.3, 0), Eigen::Vector3d(0.2, 1, 0.5)}) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.6, axis.normalized()));
    d_->qpos[3] = q.w(), d_->qpos[4] = q.x(), d_->qpos[5] = q.y(), d_->qpos[6] = q.z();
    const Eigen::Vector3d com = Com();
    const std::optional<Eigen::Vector2d> zmp = DynamicZmp(m_.get(), d_.get(), floor_z);
    ASSERT_TRUE(zmp.has_value());
    EXPECT_NEAR(zmp->x(), com.x(), 1e-9) << axis.transpose();
    EXPECT_NEAR(zmp->y(), com.y(), 1e-9) << axis.transpose();
  }
}

TEST_F(DynamicZmpTest, UniformAccelerationMovesItBackByHeightTimesAOverG) {
  const double floor_z = humanoid_->floor_height_m, a = 2.0, g = std::abs(m_->opt.gravity[2]);
  const Eigen::Vector3d com = Com();
  d_->qacc[0] = a;  // the whole body translates: every link accelerates by a along x
  const std::optional<Eigen::Vector2d> zmp = DynamicZmp(m_.get(), d_.get(), floor_z);
  ASSERT_TRUE(zmp.has_value());
  EXPECT_NEAR(zmp->x(), com.x() - (com.z() - floor_z) * a / g, 1e-9);
  EXPECT_NEAR(zmp->y(), com.y(), 1e-9);
  d_->qacc[0] = 0;
  d_->qacc[2] = -g;  // free fall: the ground supplies nothing
  EXPECT_FALSE(DynamicZmp(m_.get(), d_.get(), floor_z).has_value());
}

TEST(ContactCentreOfPressure, BoxRestingOnTheFloorPressesAtItsCentre) {
  char error[256] = "";
  auto vfs = std::make_unique<mjVFS>();  // large: not on the stack
  mj_defaultVFS(vfs.get());
  const char* xml = R"(<mujoco><worldbody><geom type="plane" size="5 5 0.1"/>
    <body pos="0.3 -0.2 0.1"><freejoint/><geom type="box" size="0.2 0.1 0.1" mass="4"/></body>
    </worldbody></mujoco>)";
  ASSERT_EQ(mj_makeEmptyFileVFS(vfs.get(), "box.xml", static_cast<int>(std::strlen(xml))), 0);
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "box.xml")], xml, std::strlen(xml));
  physics::MjModelPtr m(mj_loadXML("box.xml", vfs.get(), error, sizeof error));
  mj_deleteVFS(vfs.get());
  ASSERT_TRUE(m) << error;
  physics::MjDataPtr d(mj_makeData(m.get()));
  EXPECT_FALSE(ContactCentreOfPressure(m.get(), d.get()).has_value());  // before mj_forward: no contacts
  for (int i = 0; i < 1000; ++i) mj_step(m.get(), d.get());
  mj_forward(m.get(), d.get());
  const std::optional<Eigen::Vector2d> cop = ContactCentreOfPressure(m.get(), d.get());
  ASSERT_TRUE(cop.has_value());
  EXPECT_NEAR(cop->x(), d->qpos[0], 1e-3);
  EXPECT_NEAR(cop->y(), d->qpos[1], 1e-3);
}

}  // namespace
}  // namespace gaitspace::physics
