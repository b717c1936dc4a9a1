#include "robot/odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry.hpp"

namespace totalsim::robot {
namespace {

constexpr double kExactTol = 1e-12;  // double arithmetic, metre-scale values
// Central differences with h = 1e-6 on smooth trig: truncation ~h^2, rounding ~1e-16/h.
constexpr double kJacobianTol = 1e-8;

OdometryParams Params() {
  OdometryParams p;
  p.wheel_radius_m = 0.05;
  p.wheel_base_m = 0.30;
  p.ticks_per_rev = 1000;
  p.wheel_variance_m2_per_m = 1e-4;
  return p;
}

double MetresPerTick(const OdometryParams& p) {
  return kTwoPi * p.wheel_radius_m / p.ticks_per_rev;
}

TEST(OdometryTest, StraightTicksGiveTheRolledDistance) {
  const OdometryParams p = Params();
  Pose2 start;
  start.theta = kPi / 2;
  Odometry odo(p, start, 0, 0);
  for (int i = 1; i <= 500; ++i) odo.Update(3 * i, 3 * i);
  EXPECT_NEAR(odo.pose().p.x(), 0.0, kExactTol);
  EXPECT_NEAR(odo.pose().p.y(), 1500 * MetresPerTick(p), kExactTol);
  EXPECT_NEAR(odo.pose().theta, kPi / 2, kExactTol);
  EXPECT_NEAR(odo.distance_m(), 1500 * MetresPerTick(p), kExactTol);
  // Variance of x along the heading... the along-track variance is k D / 2 (two wheels, each
  // k D, averaged); with heading +y that is P(1, 1).
  EXPECT_NEAR(odo.covariance()(1, 1), p.wheel_variance_m2_per_m * odo.distance_m() / 2, 1e-12);
}

TEST(OdometryTest, InPlaceTurnChangesOnlyTheHeading) {
  const OdometryParams p = Params();
  Odometry odo(p, Pose2{}, 0, 0);
  const int ticks = 200;
  const OdometryIncrement u = odo.Update(-ticks, ticks);
  EXPECT_NEAR(u.delta_s_m, 0.0, kExactTol);
  EXPECT_NEAR(u.delta_theta_rad, 2 * ticks * MetresPerTick(p) / p.wheel_base_m, kExactTol);
  EXPECT_NEAR(odo.pose().p.norm(), 0.0, kExactTol);
}

TEST(OdometryTest, ConstantWheelRatioTracesTheKinematicCircle) {
  const OdometryParams p = Params();
  Odometry odo(p, Pose2{}, 0, 0);
  // 2 and 3 ticks per update: R = (b / 2) (3 + 2) / (3 - 2) = 0.75 m, centre (0, R).
  const double radius = 0.5 * p.wheel_base_m * 5.0;
  for (int i = 1; i <= 3000; ++i) {
    odo.Update(2 * i, 3 * i);
    // Midpoint integration of a constant arc is exact up to a chord effect of O(dtheta^2).
    EXPECT_NEAR((odo.pose().p - Eigen::Vector2d(0.0, radius)).norm(), radius, 1e-6);
  }
}

TEST(OdometryTest, JacobiansMatchFiniteDifferences) {
  Pose2 x;
  x.p = {0.3, -1.2};
  x.theta = 2.5;
  const OdometryIncrement u{0.07, -0.2};
  const MotionJacobians J = IncrementJacobians(x, u);
  constexpr double h = 1e-6;
  auto f = [](const Pose2& pose, const OdometryIncrement& inc) {
    const Pose2 n = ApplyIncrement(pose, inc);
    return Eigen::Vector3d(n.p.x(), n.p.y(), n.theta);
  };
  for (int k = 0; k < 3; ++k) {
    Pose2 plus = x;
    Pose2 minus = x;
    if (k < 2) {
      plus.p[k] += h;
      minus.p[k] -= h;
    } else {
      plus.theta += h;
      minus.theta -= h;
    }
    const Eigen::Vector3d column = (f(plus, u) - f(minus, u)) / (2 * h);
    EXPECT_LT((column - J.F_x.col(k)).norm(), kJacobianTol) << "F_x column " << k;
  }
  for (int k = 0; k < 2; ++k) {
    OdometryIncrement plus = u;
    OdometryIncrement minus = u;
    (k == 0 ? plus.delta_s_m : plus.delta_theta_rad) += h;
    (k == 0 ? minus.delta_s_m : minus.delta_theta_rad) -= h;
    const Eigen::Vector3d column = (f(x, plus) - f(x, minus)) / (2 * h);
    EXPECT_LT((column - J.F_u.col(k)).norm(), kJacobianTol) << "F_u column " << k;
  }
}

TEST(OdometryTest, IncrementCovarianceFollowsTheWheelModel) {
  const double k = 1e-4;
  const double b = 0.3;
  const Eigen::Matrix2d Q = IncrementCovariance(0.01, 0.03, k, b);
  const double var_r = k * 0.03;
  const double var_l = k * 0.01;
  EXPECT_NEAR(Q(0, 0), (var_r + var_l) / 4, 1e-15);
  EXPECT_NEAR(Q(1, 1), (var_r + var_l) / (b * b), 1e-15);
  EXPECT_NEAR(Q(0, 1), (var_r - var_l) / (2 * b), 1e-15);
  EXPECT_EQ(Q(0, 1), Q(1, 0));
  // Covariance grows with distance, not with the update rate: 1 update or 100 of 1/100 each.
  const OdometryParams p = Params();
  Odometry coarse(p, Pose2{}, 0, 0);
  Odometry fine(p, Pose2{}, 0, 0);
  coarse.Update(100, 100);
  for (int i = 1; i <= 100; ++i) fine.Update(i, i);
  EXPECT_NEAR(coarse.covariance()(0, 0), fine.covariance()(0, 0), 1e-15);
}

}  // namespace
}  // namespace totalsim::robot
