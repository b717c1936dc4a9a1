#pragma once
/// Differential-drive kinematics: body twist (v, omega) <-> wheel speeds, with saturation and
/// an acceleration (slew) limit that keep the commanded curvature.

namespace totalsim::robot {

/// Wheel angular speeds (rad/s), positive rolling forward.
struct WheelSpeeds {
  double left_rad_s = 0.0;
  double right_rad_s = 0.0;
};

/// Forward speed v (m/s) of the axle midpoint and yaw rate omega (rad/s, counter-clockwise).
struct Twist {
  double v_m_s = 0.0;
  double omega_rad_s = 0.0;
};

/// wl = (v - omega b/2) / r, wr = (v + omega b/2) / r; r wheel radius, b wheel base (m).
WheelSpeeds TwistToWheelSpeeds(const Twist& twist, double wheel_radius_m, double wheel_base_m);

/// v = r (wr + wl) / 2, omega = r (wr - wl) / b.
Twist WheelSpeedsToTwist(const WheelSpeeds& wheels, double wheel_radius_m, double wheel_base_m);

/// Scales both wheels by one factor so that max(|wl|, |wr|) <= max_rad_s: the ratio wr/wl, hence
/// the path curvature, is kept. Unchanged if already within the limit. max_rad_s > 0.
WheelSpeeds SaturateWheelSpeeds(const WheelSpeeds& wheels, double max_rad_s);

/// Moves current towards target by at most max_change_rad_s on either wheel, scaling both changes
/// by one factor (the command moves along a straight line in wheel-speed space). max_change <= 0
/// means no limit: returns target.
WheelSpeeds SlewWheelSpeeds(const WheelSpeeds& current, const WheelSpeeds& target,
                            double max_change_rad_s);

}  // namespace totalsim::robot
