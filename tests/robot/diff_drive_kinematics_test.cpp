#include "robot/diff_drive_kinematics.hpp"

#include <gtest/gtest.h>

namespace totalsim::robot {
namespace {

constexpr double kR = 0.05;
constexpr double kB = 0.30;
constexpr double kTol = 1e-12;  // pure arithmetic on O(10) numbers

TEST(DiffDriveKinematicsTest, TwistAndWheelSpeedsRoundTrip) {
  const WheelSpeeds w = TwistToWheelSpeeds({0.4, 1.0}, kR, kB);
  EXPECT_NEAR(w.left_rad_s, (0.4 - 0.15) / kR, kTol);
  EXPECT_NEAR(w.right_rad_s, (0.4 + 0.15) / kR, kTol);
  const Twist t = WheelSpeedsToTwist(w, kR, kB);
  EXPECT_NEAR(t.v_m_s, 0.4, kTol);
  EXPECT_NEAR(t.omega_rad_s, 1.0, kTol);
}

TEST(DiffDriveKinematicsTest, SaturationKeepsTheCurvature) {
  const WheelSpeeds w = SaturateWheelSpeeds({30.0, -10.0}, 20.0);
  EXPECT_NEAR(w.left_rad_s, 20.0, kTol);
  EXPECT_NEAR(w.right_rad_s, -20.0 / 3.0, kTol);
  const Twist before = WheelSpeedsToTwist({30.0, -10.0}, kR, kB);
  const Twist after = WheelSpeedsToTwist(w, kR, kB);
  EXPECT_NEAR(before.omega_rad_s / before.v_m_s, after.omega_rad_s / after.v_m_s, kTol);
  const WheelSpeeds within = SaturateWheelSpeeds({5.0, -6.0}, 20.0);
  EXPECT_EQ(within.left_rad_s, 5.0);
  EXPECT_EQ(within.right_rad_s, -6.0);
}

TEST(DiffDriveKinematicsTest, SlewLimitsTheLargerChange) {
  const WheelSpeeds w = SlewWheelSpeeds({0.0, 0.0}, {10.0, 5.0}, 0.02);
  EXPECT_NEAR(w.left_rad_s, 0.02, kTol);
  EXPECT_NEAR(w.right_rad_s, 0.01, kTol);
  const WheelSpeeds done = SlewWheelSpeeds({9.99, 4.995}, {10.0, 5.0}, 0.02);
  EXPECT_EQ(done.left_rad_s, 10.0);
  const WheelSpeeds unlimited = SlewWheelSpeeds({0.0, 0.0}, {10.0, 5.0}, 0.0);
  EXPECT_EQ(unlimited.right_rad_s, 5.0);
}

}  // namespace
}  // namespace totalsim::robot
