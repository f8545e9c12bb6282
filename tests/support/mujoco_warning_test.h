// The test fixture every MuJoCo test derives from: a MuJoCo warning during a test (of any
// mjData: mju_user_warning sees them all) fails that test, with the warning's text.
#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

namespace gaitspace::testing {

class MujocoWarningTest : public ::testing::Test {
 protected:
  // Derived fixtures that override these call them first (SetUp) and last (TearDown).
  void SetUp() override {
    Warnings().clear();
    previous_ = mju_user_warning;
    mju_user_warning = [](const char* msg) { Warnings().emplace_back(msg); };
  }
  void TearDown() override {
    mju_user_warning = previous_;
    for (const std::string& w : Warnings()) ADD_FAILURE() << "MuJoCo warning: " << w;
  }

 private:
  static std::vector<std::string>& Warnings() {
    static std::vector<std::string> w;  // one list for the program (an inline function's static)
    return w;
  }
  void (*previous_)(const char*) = nullptr;
};

}  // namespace gaitspace::testing
