#include "robot/waypoint_follower.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace totalsim::robot {

WaypointFollower::WaypointFollower(ControllerParams params) : params_(std::move(params)) {
  params_.Validate();
}

void WaypointFollower::Reset() {
  target_ = 0;
  laps_ = 0;
  finished_ = false;
}

Twist WaypointFollower::Update(const Pose2& X_WB_estimate) {
  if (finished_) return {};
  const std::size_t n = params_.waypoints_W.size();
  Eigen::Vector2d to_target = params_.waypoints_W[target_] - X_WB_estimate.p;
  // Skip every waypoint already within tolerance; at most n per tick, so a looping route whose
  // waypoints all lie within the tolerance cannot spin forever.
  for (std::size_t skipped = 0; to_target.norm() <= params_.waypoint_tolerance_m; ++skipped) {
    if (target_ + 1 < n) {
      ++target_;
    } else if (params_.loop) {
      target_ = 0;
      ++laps_;
    } else {
      finished_ = true;
      return {};
    }
    if (skipped + 1 >= n) return {};
    to_target = params_.waypoints_W[target_] - X_WB_estimate.p;
  }

  const double distance = to_target.norm();
  const double heading_error =
      WrapToPi(std::atan2(to_target.y(), to_target.x()) - X_WB_estimate.theta);
  Twist command;
  command.omega_rad_s = std::clamp(params_.heading_gain * heading_error,
                                   -params_.max_turn_rate_rad_s, params_.max_turn_rate_rad_s);
  if (std::abs(heading_error) <= params_.turn_in_place_threshold_rad) {
    command.v_m_s = params_.speed_m_s * std::max(std::cos(heading_error), 0.0);
    const bool last = !params_.loop && target_ + 1 == n;
    if (last && params_.approach_distance_m > 0.0) {
      command.v_m_s *= std::min(1.0, distance / params_.approach_distance_m);
    }
  }
  return command;
}

}  // namespace totalsim::robot
