// foot_contact.h: contact by height relative to the point's own lowest height, and skate as
// the horizontal travel between consecutive contact frames.
#include "gaitspace/gait/foot_contact.h"

#include <cmath>

#include <gtest/gtest.h>

namespace gaitspace::gait {
namespace {

TEST(FootContactTest, EmptyPathHasNoContactAndNoTravel) {
  const Eigen::Matrix3Xd none(3, 0);
  EXPECT_TRUE(FootContacts(none).empty());
  EXPECT_EQ(ContactTravel(none, {}), 0.0);
}

// A point dragged along the floor at 0.3 m/s for 1 s travels 0.3 m; lifting it 5 cm halfway
// through removes the lifted frames from the contact and from the travel.
TEST(FootContactTest, DraggedPointTravelsItsSpeedTimesTime) {
  const int n = 101;
  const double dt = 0.01, v = 0.3;
  Eigen::Matrix3Xd p(3, n);
  for (int i = 0; i < n; ++i) p.col(i) = Eigen::Vector3d(v * i * dt, 0.1 * v * i * dt, 0.04);
  const std::vector<bool> all = FootContacts(p);
  for (bool c : all) EXPECT_TRUE(c);
  EXPECT_NEAR(ContactTravel(p, all), std::hypot(1.0, 0.1) * v * (n - 1) * dt, 1e-12);

  for (int i = 40; i < 60; ++i) p(2, i) = 0.09;
  const std::vector<bool> lifted = FootContacts(p);
  for (int i = 0; i < n; ++i) EXPECT_EQ(lifted[static_cast<size_t>(i)], i < 40 || i >= 60) << i;
  // Steps 39->40 ... 59->60 touch a lifted frame: 21 of the 100 steps do not count.
  EXPECT_NEAR(ContactTravel(p, lifted), std::hypot(1.0, 0.1) * v * 79 * dt, 1e-12);
}

TEST(FootContactTest, PlantedPointDoesNotSkateAndToleranceIsRelativeToItsLowestHeight) {
  Eigen::Matrix3Xd p(3, 4);
  p << 1, 1, 1, 2,  //
      0, 0, 0, 0,   //
      0.30, 0.31, 0.319, 0.35;  // a joint 30 cm up: the floor is its own lowest height
  const std::vector<bool> c = FootContacts(p, 0.02);
  EXPECT_EQ(c, (std::vector<bool>{true, true, true, false}));
  EXPECT_EQ(ContactTravel(p, c), 0.0);
}

}  // namespace
}  // namespace gaitspace::gait
