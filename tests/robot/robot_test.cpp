#include "robot/robot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "core/validation.hpp"
#include "robot/waypoint_follower.hpp"
#include "sim/test_scene.hpp"
#include "sim/world.hpp"

namespace totalsim::robot {
namespace {

// Over a 4 m square loop with fine encoders the odometry errs by the 0.5 % rolling-radius
// loss of the simulated contacts (about 2 cm along track) plus small slips at the corners.
constexpr double kSquareLoopOdometryTol_m = 0.06;
constexpr double kSquareLoopHeadingTol_rad = DegToRad(3.0);
// 2.5 m/s^2 at the tread, well inside what wheel friction transmits without slipping.
constexpr double kWheelAccel_rad_s2 = 50.0;

struct LoopResult {
  double position_error_m;       ///< at the end
  double heading_error_rad;      ///< at the end
  double rms_heading_error_rad;  ///< over the whole run
  bool finished;
};

// Drives a 1 m square with the waypoint follower on the true pose and compares the odometry
// with the truth at the end.
LoopResult DriveSquare(int ticks_per_rev) {
  sim::World world(sim::PhysicsParams{}, sim::testing::LargeArena(), sim::testing::ThreeBeacons());
  RobotParams params;
  params.encoder_ticks_per_rev = ticks_per_rev;
  // Without a slew limit every command step makes the wheels slip (the 2 N m motors push 40 N
  // at the tread, friction holds about 14 N per wheel), and odometry loses degrees per corner.
  params.max_wheel_accel_rad_s2 = kWheelAccel_rad_s2;
  Robot robot(world, params, Pose2{}, 1);
  ControllerParams controller;
  controller.waypoints_W = {{1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}, {0.0, 0.0}};
  controller.feedback = FeedbackSource::kTruth;
  WaypointFollower follower(controller);
  double sum_sq = 0.0;
  int n = 0;
  for (; n < 40000 && !follower.finished(); ++n) {
    const Twist cmd = follower.Update(robot.TruePose());
    robot.SetCommand(cmd.v_m_s, cmd.omega_rad_s);
    robot.Step();
    const double e = WrapToPi(robot.TruePose().theta - robot.odometry().pose().theta);
    sum_sq += e * e;
  }
  const Pose2 truth = robot.TruePose();
  const Pose2 odo = robot.odometry().pose();
  return {(truth.p - odo.p).norm(), std::abs(WrapToPi(truth.theta - odo.theta)),
          std::sqrt(sum_sq / n), follower.finished()};
}

TEST(RobotTest, OdometryStaysCloseOverASquareLoop) {
  const LoopResult fine = DriveSquare(4096);
  ASSERT_TRUE(fine.finished);
  EXPECT_LT(fine.position_error_m, kSquareLoopOdometryTol_m);
  EXPECT_LT(fine.heading_error_rad, kSquareLoopHeadingTol_rad);
  const LoopResult coarse = DriveSquare(64);
  ASSERT_TRUE(coarse.finished);
  // 64 ticks/rev: a tick is 4.9 mm of travel, 16 mrad of heading between the wheels. The
  // quantization error does not accumulate (readings telescope), so the end errors are alike;
  // along the way the coarse heading is off by up to a tick difference.
  EXPECT_GT(coarse.rms_heading_error_rad, fine.rms_heading_error_rad);
  std::printf(
      "square loop odometry error at the end / RMS heading: 4096 ticks %.4f m %.3f deg /"
      " %.3f deg; 64 ticks %.4f m %.3f deg / %.3f deg\n",
      fine.position_error_m, RadToDeg(fine.heading_error_rad), RadToDeg(fine.rms_heading_error_rad),
      coarse.position_error_m, RadToDeg(coarse.heading_error_rad),
      RadToDeg(coarse.rms_heading_error_rad));
}

class RobotStepTest : public ::testing::Test {
 protected:
  RobotStepTest()
      : world_(sim::PhysicsParams{}, sim::testing::LargeArena(), sim::testing::ThreeBeacons()) {}
  sim::World world_;
};

TEST_F(RobotStepTest, SaturatesCommandsKeepingTheCurvature) {
  RobotParams params;
  Robot robot(world_, params, Pose2{}, 1);
  robot.SetCommand(5.0, 10.0);
  const WheelSpeeds w = robot.wheel_command();
  EXPECT_NEAR(std::max(std::abs(w.left_rad_s), std::abs(w.right_rad_s)),
              params.max_wheel_speed_rad_s, 1e-12);
  const Twist t = WheelSpeedsToTwist(w, params.wheel_radius_m, params.wheel_base_m);
  EXPECT_NEAR(t.omega_rad_s / t.v_m_s, 10.0 / 5.0, 1e-12);
  EXPECT_THROW(robot.SetCommand(std::nan(""), 0.0), std::invalid_argument);
}

TEST_F(RobotStepTest, AccelerationLimitRampsTheMotorTargets) {
  RobotParams params;
  params.max_wheel_accel_rad_s2 = 10.0;
  Robot robot(world_, params, Pose2{}, 1);
  robot.SetWheelCommand({10.0, 10.0});
  for (int i = 0; i < 500; ++i) robot.Step();
  EXPECT_NEAR(robot.wheel_targets().left_rad_s, 5.0, 1e-9);  // 10 rad/s^2 for 0.5 s
  for (int i = 0; i < 600; ++i) robot.Step();
  EXPECT_EQ(robot.wheel_targets().right_rad_s, 10.0);
}

TEST_F(RobotStepTest, RejectsInvalidParams) {
  RobotParams params;
  params.wheel_base_m = 0.0;
  EXPECT_THROW(Robot(world_, params, Pose2{}, 1), ValidationError);
}

TEST(RobotNoiseTest, TickNoiseIsReproducibleFromTheSeed) {
  auto run = [](std::uint64_t seed) {
    sim::World world(sim::PhysicsParams{}, sim::testing::LargeArena(),
                     sim::testing::ThreeBeacons());
    RobotParams params;
    params.encoder_tick_noise_std_ticks = 1.5;
    Robot robot(world, params, Pose2{}, seed);
    robot.SetWheelCommand({6.0, 7.0});
    for (int i = 0; i < 500; ++i) robot.Step();
    return std::pair(robot.left_ticks() * 1000003 + robot.right_ticks(), robot.odometry().pose());
  };
  const auto a = run(5);
  const auto b = run(5);
  const auto c = run(6);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second.p, b.second.p);
  EXPECT_NE(a.first, c.first);
}

TEST_F(RobotStepTest, TeleportMovesTheTruthButNotTheOdometry) {
  Robot robot(world_, RobotParams{}, Pose2{}, 1);
  robot.SetCommand(0.3, 0.0);
  for (int i = 0; i < 1000; ++i) robot.Step();
  const Pose2 odo_before = robot.odometry().pose();
  Pose2 target;
  target.p = {-3.0, 2.0};
  target.theta = 1.0;
  EXPECT_EQ(robot.teleports(), 0);
  robot.Teleport(target);
  EXPECT_EQ(robot.teleports(), 1) << "counted, so that a runner can tell a jump from motion";
  robot.SetCommand(0.0, 0.0);
  robot.Step();
  EXPECT_LT((robot.TruePose().p - target.p).norm(), 1e-3);
  // The odometry moves by at most what the wheels turned in one step, not by 3.6 m.
  EXPECT_LT((robot.odometry().pose().p - odo_before.p).norm(), 1e-3);
  EXPECT_EQ(robot.wheel_targets().left_rad_s, 0.0);
}

}  // namespace
}  // namespace totalsim::robot
