#include "robot/diff_drive_kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace totalsim::robot {

WheelSpeeds TwistToWheelSpeeds(const Twist& twist, double wheel_radius_m, double wheel_base_m) {
  const double half_b = 0.5 * wheel_base_m;
  return {(twist.v_m_s - twist.omega_rad_s * half_b) / wheel_radius_m,
          (twist.v_m_s + twist.omega_rad_s * half_b) / wheel_radius_m};
}

Twist WheelSpeedsToTwist(const WheelSpeeds& wheels, double wheel_radius_m, double wheel_base_m) {
  return {0.5 * wheel_radius_m * (wheels.right_rad_s + wheels.left_rad_s),
          wheel_radius_m * (wheels.right_rad_s - wheels.left_rad_s) / wheel_base_m};
}

WheelSpeeds SaturateWheelSpeeds(const WheelSpeeds& wheels, double max_rad_s) {
  const double peak = std::max(std::abs(wheels.left_rad_s), std::abs(wheels.right_rad_s));
  if (peak <= max_rad_s) return wheels;
  const double scale = max_rad_s / peak;
  return {wheels.left_rad_s * scale, wheels.right_rad_s * scale};
}

WheelSpeeds SlewWheelSpeeds(const WheelSpeeds& current, const WheelSpeeds& target,
                            double max_change_rad_s) {
  if (max_change_rad_s <= 0.0) return target;
  const double dl = target.left_rad_s - current.left_rad_s;
  const double dr = target.right_rad_s - current.right_rad_s;
  const double peak = std::max(std::abs(dl), std::abs(dr));
  if (peak <= max_change_rad_s) return target;
  const double scale = max_change_rad_s / peak;
  return {current.left_rad_s + dl * scale, current.right_rad_s + dr * scale};
}

}  // namespace totalsim::robot
