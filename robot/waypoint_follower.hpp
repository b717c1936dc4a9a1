#pragma once
/// Waypoint follower: steers towards each waypoint in turn on whatever pose it is handed each
/// control tick (truth, odometry or a localizer's estimate; see ControllerParams::feedback).
///
/// Control law, with e the heading error to the current waypoint at distance d:
///   omega = clamp(heading_gain * e, +/- max_turn_rate_rad_s)
///   v = 0 (turn in place) if |e| > turn_in_place_threshold_rad, else speed_m_s * max(cos e, 0),
///   times min(1, d / approach_distance_m) on the last waypoint of a non-looping route.
/// A waypoint is reached within waypoint_tolerance_m; after the last one the follower either
/// starts over (loop) or reports finished() and commands zero from then on.

#include <cstddef>

#include "core/geometry.hpp"
#include "robot/diff_drive_kinematics.hpp"
#include "robot/robot_params.hpp"

namespace totalsim::robot {

class WaypointFollower {
 public:
  /// Validates params (throws ValidationError naming the field).
  explicit WaypointFollower(ControllerParams params);

  /// One control tick: the twist command for a robot believed to be at X_WB_estimate.
  Twist Update(const Pose2& X_WB_estimate);

  /// True once the last waypoint of a non-looping route was reached.
  bool finished() const { return finished_; }
  /// Index of the waypoint being driven to.
  std::size_t target_index() const { return target_; }
  /// How many times a looping route went through its last waypoint.
  int laps_completed() const { return laps_; }
  const ControllerParams& params() const { return params_; }

  /// Back to the first waypoint, not finished.
  void Reset();

 private:
  ControllerParams params_;
  std::size_t target_ = 0;
  int laps_ = 0;
  bool finished_ = false;
};

}  // namespace totalsim::robot
