#include "sim/diff_drive_body.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/test_scene.hpp"
#include "sim/world.hpp"

namespace totalsim::sim {
namespace {

// Measured: 4.9745 m of r*w*t = 5.000 m at 10 rad/s for 10 s. The wheels reach speed within a
// few ms (the wheel angle is 99.996 of 100 rad), so the 0.5 % gap is the effective rolling
// radius: the contacts settle about 0.25 mm into the ground. Allow 1 %.
constexpr double kRollingLossFraction = 0.01;
// The hinges are soft with 10 solver iterations (PhysicsParams default): the wheels toe in by
// a hair and a straight run veers steadily, measured 0.56 deg over 5 m (0.004 deg with 30
// iterations). Allow 1 deg.
constexpr double kStraightHeadingDrift_rad = DegToRad(1.0);
// Circle radius and turn angle: the same rolling-radius loss, plus wheel scrub on turns.
constexpr double kCircleRadiusFraction = 0.02;
constexpr double kTurnAngleFraction = 0.03;

class DiffDriveBodyTest : public ::testing::Test {
 protected:
  DiffDriveBodyTest() : world_(PhysicsParams{}, testing::LargeArena(), testing::ThreeBeacons()) {}

  DiffDriveBody& AddBody(const Pose2& X_WB = Pose2{}) {
    return world_.AddDiffDriveBody(config_, X_WB);
  }
  void Run(double seconds) {
    const int steps = static_cast<int>(std::lround(seconds / world_.step_s()));
    for (int i = 0; i < steps; ++i) world_.Step();
  }

  DiffDriveBodyConfig config_;
  World world_;
};

TEST_F(DiffDriveBodyTest, StartsAtTheRequestedPose) {
  Pose2 start;
  start.p = {1.0, -2.0};
  start.theta = 0.7;
  DiffDriveBody& body = AddBody(start);
  Run(0.2);  // settle on the ground
  const Pose2 pose = body.TruePose();
  EXPECT_NEAR(pose.p.x(), 1.0, 1e-3);  // settling moves it by well under a millimetre
  EXPECT_NEAR(pose.p.y(), -2.0, 1e-3);
  EXPECT_NEAR(pose.theta, 0.7, 1e-3);
  EXPECT_NEAR(body.TruePose3d().translation().z(), 0.0, 1e-3);
}

TEST_F(DiffDriveBodyTest, PositiveWheelSpeedDrivesForward) {
  Pose2 start;
  start.theta = kPi / 2;  // facing +y
  DiffDriveBody& body = AddBody(start);
  body.SetWheelSpeeds(5.0, 5.0);
  Run(1.0);
  EXPECT_GT(body.TruePose().p.y(), 0.2);
  EXPECT_GT(body.left_wheel_angle_rad(), 4.0);
  EXPECT_GT(body.right_wheel_angle_rad(), 4.0);
  EXPECT_GT(body.TrueTwist().x(), 0.2);
  body.SetWheelSpeeds(-5.0, -5.0);
  Run(2.0);
  EXPECT_LT(body.TruePose().p.y(), 0.0);
}

TEST_F(DiffDriveBodyTest, StraightDriveCoversROmegaT) {
  Pose2 start;
  start.p = {-5.0, 0.0};
  DiffDriveBody& body = AddBody(start);
  constexpr double kWheel_rad_s = 10.0;
  constexpr double kDuration_s = 10.0;
  body.SetWheelSpeeds(kWheel_rad_s, kWheel_rad_s);
  Run(kDuration_s);
  const double expected_m = config_.wheel_radius_m * kWheel_rad_s * kDuration_s;
  const Pose2 pose = body.TruePose();
  const double travelled_m = (pose.p - start.p).norm();
  EXPECT_LT(travelled_m, expected_m);
  EXPECT_GT(travelled_m, expected_m * (1.0 - kRollingLossFraction));
  EXPECT_LT(std::abs(pose.theta), kStraightHeadingDrift_rad);
  // The unwrapped wheel angles went far past +/-pi: 100 rad each.
  EXPECT_NEAR(body.left_wheel_angle_rad(), kWheel_rad_s * kDuration_s, 0.05);
  EXPECT_NEAR(body.right_wheel_angle_rad(), kWheel_rad_s * kDuration_s, 0.05);
}

TEST_F(DiffDriveBodyTest, DifferentWheelSpeedsTraceTheKinematicCircle) {
  DiffDriveBody& body = AddBody();
  constexpr double kLeft = 4.0;
  constexpr double kRight = 6.0;
  const double radius_m = 0.5 * config_.wheel_base_m * (kRight + kLeft) / (kRight - kLeft);
  const Eigen::Vector2d centre(0.0, radius_m);  // left of a robot at the origin facing +x
  body.SetWheelSpeeds(kLeft, kRight);
  Run(0.2);  // acceleration phase
  double sum = 0.0;
  int n = 0;
  for (int i = 0; i < 40; ++i) {  // 4 s: about 1.1 turns at omega = r (wr - wl) / b
    Run(0.1);
    const double d = (body.TruePose().p - centre).norm();
    EXPECT_NEAR(d, radius_m, kCircleRadiusFraction * radius_m) << "t = " << world_.time_s();
    sum += d;
    ++n;
  }
  EXPECT_NEAR(sum / n, radius_m, kCircleRadiusFraction * radius_m);
}

TEST_F(DiffDriveBodyTest, TurnInPlaceChangesHeadingByROverBTimesDeltaOmegaT) {
  DiffDriveBody& body = AddBody();
  constexpr double kWheel = 4.0;
  constexpr double kDuration_s = 3.0;
  body.SetWheelSpeeds(-kWheel, kWheel);
  double heading = 0.0;  // unwrapped
  double last = body.TruePose().theta;
  const int steps = static_cast<int>(kDuration_s / world_.step_s());
  for (int i = 0; i < steps; ++i) {
    world_.Step();
    const double now = body.TruePose().theta;
    heading += WrapToPi(now - last);
    last = now;
  }
  const double expected =
      config_.wheel_radius_m / config_.wheel_base_m * (2.0 * kWheel) * kDuration_s;
  EXPECT_GT(expected, kPi);  // the check crosses the +/-pi wrap
  EXPECT_NEAR(heading, expected, kTurnAngleFraction * expected);
  EXPECT_LT(body.TruePose().p.norm(), 0.01);  // it turned about the axle midpoint
}

TEST_F(DiffDriveBodyTest, TeleportMovesStopsAndKeepsWheelAngles) {
  DiffDriveBody& body = AddBody();
  body.SetWheelSpeeds(8.0, 6.0);
  Run(1.0);
  const double left = body.left_wheel_angle_rad();
  const double right = body.right_wheel_angle_rad();
  Pose2 target;
  target.p = {2.0, 3.0};
  target.theta = -2.0;
  body.SetWheelSpeeds(0.0, 0.0);
  body.Teleport(target);
  EXPECT_NEAR(body.TruePose().p.x(), 2.0, 1e-5);
  EXPECT_NEAR(body.TruePose().p.y(), 3.0, 1e-5);
  EXPECT_NEAR(body.TruePose().theta, -2.0, 1e-5);
  EXPECT_EQ(body.TrueTwist().norm(), 0.0);
  world_.Step();
  // A step later nothing has jumped: the encoders did not see the kidnapping.
  EXPECT_NEAR(body.left_wheel_angle_rad(), left, 1e-3);
  EXPECT_NEAR(body.right_wheel_angle_rad(), right, 1e-3);
  Run(0.5);
  EXPECT_NEAR((body.TruePose().p - target.p).norm(), 0.0, 2e-3);  // settles where it was put
  body.SetWheelSpeeds(5.0, 5.0);
  Run(1.0);
  const Eigen::Vector2d moved = body.TruePose().p - target.p;
  EXPECT_GT(moved.dot(Eigen::Vector2d(std::cos(-2.0), std::sin(-2.0))), 0.2);
}

TEST(DiffDriveBodyTiltTest, LevelOnTheFloorPitchedWithTheWheelsOnAStep) {
  // A 1.5 cm high slab from x = 1 m on: the wheels climb it first, the caster 0.195 m later.
  ArenaConfig arena = testing::LargeArena();
  ObstacleConfig slab;
  slab.type = ObstacleConfig::Type::kBox;
  slab.p_W = {2.0, 0.0};
  slab.size_m = {2.0, 2.0};
  slab.height_m = 0.015;
  arena.obstacles.push_back(slab);
  World world(PhysicsParams{}, arena, testing::ThreeBeacons());
  const DiffDriveBodyConfig config;
  DiffDriveBody& body = world.AddDiffDriveBody(config, Pose2{});
  for (int i = 0; i < 200; ++i) world.Step();
  EXPECT_LT(body.TiltRad(), DegToRad(0.01)) << "standing level on the floor";
  // With the wheel centres 1.5 cm higher than level and the caster on the floor: the vector from
  // the caster centre to the wheel centre, (0.195, 0.02) m in the chassis frame (axle 0.075 m
  // ahead of the chassis centre, caster radius 0.03 m at the rear end, wheel centres 1 cm and
  // caster centre 3 cm below the chassis centre), rises by 0.02 + 0.015 m: the pitch is
  // asin(0.035 / |v|) - atan(0.02 / 0.195).
  const double v = std::hypot(0.195, 0.02);
  const double expected = std::asin(0.035 / v) - std::atan(0.02 / 0.195);
  body.SetWheelSpeeds(8.0, 8.0);
  double tilt_on_step = -1.0;
  for (int i = 0; i < 5000 && tilt_on_step < 0.0; ++i) {
    world.Step();
    // TiltRad agrees with the 3-D pose's z axis.
    const double z_z = body.TruePose3d().linear()(2, 2);
    ASSERT_NEAR(std::cos(body.TiltRad()), z_z, 1e-6);
    // Axle 0.1 m past the edge: wheels on top, the caster still 0.095 m before it.
    if (body.TruePose().p.x() > 1.1) tilt_on_step = body.TiltRad();
  }
  // Slack: the contacts settle 0.25 mm into the solids (tests above), 0.1 deg of pitch.
  EXPECT_NEAR(tilt_on_step, expected, DegToRad(0.2))
      << "expected " << RadToDeg(expected) << " deg, got " << RadToDeg(tilt_on_step);
}

TEST_F(DiffDriveBodyTest, RejectsBadConfigAndCommands) {
  DiffDriveBodyConfig bad;
  bad.wheel_radius_m = 0.0;
  EXPECT_THROW(world_.AddDiffDriveBody(bad, Pose2{}), std::invalid_argument);
  DiffDriveBody& body = AddBody();
  EXPECT_THROW(body.SetWheelSpeeds(std::nan(""), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace totalsim::sim
