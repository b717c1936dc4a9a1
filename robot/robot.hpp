#pragma once
/// The simulated robot as the scenario runner sees it: the Bullet body (in sim::World), its
/// two wheel encoders and the odometry that integrates them, behind one object.
///
/// Usage, per physics step:
///   sim::World world(physics, arena, beacons);
///   robot::Robot robot(world, robot_params, start_W, seed);  // validates, adds the body
///   robot::WaypointFollower follower(controller_params);
///   while (world.time_s() < duration_s) {
///     const Twist cmd = follower.Update(robot.odometry().pose());  // or robot.TruePose()
///     robot.SetCommand(cmd.v_m_s, cmd.omega_rad_s);
///     robot.Step();  // applies the command, steps the world once, reads encoders, odometry
///     // robot.TruePose(), robot.left_ticks(), robot.odometry().pose() ...
///   }
/// Robot::Step() steps the world itself (one robot per world). A runner that steps the world
/// on its own calls ApplyCommand(), world.Step(), ReadSensors() instead.
///
/// The odometry never looks at the true pose: it starts at start_W (so its frame O coincides
/// with W at t = 0) and is updated from the encoder ticks alone.

#include <cstdint>

#include "core/geometry.hpp"
#include "robot/diff_drive_kinematics.hpp"
#include "robot/odometry.hpp"
#include "robot/robot_params.hpp"
#include "robot/wheel_encoder.hpp"
#include "sim/diff_drive_body.hpp"
#include "sim/world.hpp"

namespace totalsim::robot {

class Robot {
 public:
  /// Validates params (throws ValidationError naming the field), adds the body to world at
  /// start_W. The encoder noise streams derive from seed. world must outlive the Robot.
  Robot(sim::World& world, const RobotParams& params, const Pose2& start_W, std::uint64_t seed);

  /// Body twist command: forward speed (m/s) and yaw rate (rad/s). Turned into wheel speeds and
  /// scaled down together if a wheel would exceed max_wheel_speed_rad_s (the curvature is kept).
  /// Holds until the next call. Non-finite input throws std::invalid_argument.
  void SetCommand(double v_m_s, double omega_rad_s);
  /// Wheel-speed command (rad/s), saturated the same way.
  void SetWheelCommand(const WheelSpeeds& wheels);

  /// ApplyCommand(), one world step, ReadSensors().
  void Step();
  /// Moves the motor targets towards the command within max_wheel_accel_rad_s2 * dt.
  void ApplyCommand();
  /// Reads both encoders and updates the odometry; call once after each world step.
  void ReadSensors();

  /// Moves the robot (truth only) to X_WB at rest, for a kidnapped-robot scenario. The
  /// encoders and the odometry are not told; the motor targets restart from zero.
  void Teleport(const Pose2& X_WB);
  /// Number of Teleport() calls so far: a step in which it grows moved the robot without motion.
  std::int64_t teleports() const { return teleports_; }

  Pose2 TruePose() const { return body_->TruePose(); }
  /// Latest encoder readings (ticks).
  std::int64_t left_ticks() const { return left_ticks_; }
  std::int64_t right_ticks() const { return right_ticks_; }
  const Odometry& odometry() const { return odometry_; }
  /// Command after saturation, and the motor targets actually applied (after the slew limit).
  const WheelSpeeds& wheel_command() const { return command_; }
  const WheelSpeeds& wheel_targets() const { return applied_; }

  const RobotParams& params() const { return params_; }
  sim::DiffDriveBody& body() { return *body_; }
  const sim::DiffDriveBody& body() const { return *body_; }

 private:
  RobotParams params_;
  sim::World* world_;
  sim::DiffDriveBody* body_;
  WheelEncoder left_encoder_;
  WheelEncoder right_encoder_;
  std::int64_t left_ticks_;
  std::int64_t right_ticks_;
  Odometry odometry_;
  WheelSpeeds command_;
  WheelSpeeds applied_;
  std::int64_t teleports_ = 0;
};

}  // namespace totalsim::robot
