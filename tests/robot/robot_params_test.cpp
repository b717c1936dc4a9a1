#include "robot/robot_params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/validation.hpp"

namespace totalsim::robot {
namespace {

// Expects Validate() to throw a ValidationError naming `field` and containing `value_text`.
template <typename Params>
void ExpectRejected(const Params& params, const std::string& field, const std::string& value_text) {
  try {
    params.Validate();
    FAIL() << "expected a ValidationError for " << field;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), field);
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(field + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(value_text), std::string::npos) << message;
  }
}

ControllerParams OneWaypoint() {
  ControllerParams c;
  c.waypoints_W = {{1.0, 0.0}};
  return c;
}

TEST(RobotParamsTest, DefaultsAreValid) {
  EXPECT_NO_THROW(RobotParams{}.Validate());
  EXPECT_NO_THROW(OneWaypoint().Validate());
}

TEST(RobotParamsTest, RejectsOutOfRangeValuesNamingFieldAndValue) {
  RobotParams p;
  p.wheel_radius_m = -0.1;
  ExpectRejected(p, "wheel_radius_m", "-0.1");
  ExpectRejected(p, "wheel_radius_m", "is out of range (0, 1]");
  p = {};
  p.wheel_base_m = 6.0;
  ExpectRejected(p, "wheel_base_m", "6");
  p = {};
  p.chassis_size_m.y() = 0.0;
  ExpectRejected(p, "chassis_size_m[1]", "0 is out of range");
  p = {};
  p.max_motor_torque_Nm = std::numeric_limits<double>::quiet_NaN();
  ExpectRejected(p, "max_motor_torque_Nm", "nan");
  p = {};
  p.encoder_ticks_per_rev = 0;
  ExpectRejected(p, "encoder_ticks_per_rev", "0 is out of range [1, 1000000000]");
  p = {};
  p.encoder_tick_noise_std_ticks = -1.0;
  ExpectRejected(p, "encoder_tick_noise_std_ticks", "-1");
  p = {};
  p.max_wheel_accel_rad_s2 = -5.0;
  ExpectRejected(p, "max_wheel_accel_rad_s2", "-5");
  p = {};
  p.odometry_wheel_variance_m2_per_m = 2.0;
  ExpectRejected(p, "odometry_wheel_variance_m2_per_m", "2");
}

TEST(ControllerParamsTest, RejectsOutOfRangeValuesNamingFieldAndValue) {
  ControllerParams c;
  ExpectRejected(c, "waypoints_W", "at least one");
  c = OneWaypoint();
  c.waypoints_W.push_back({std::numeric_limits<double>::infinity(), 0.0});
  ExpectRejected(c, "waypoints_W[1][0]", "inf");
  c = OneWaypoint();
  c.speed_m_s = 0.0;
  ExpectRejected(c, "speed_m_s", "0 is out of range (0, 10]");
  c = OneWaypoint();
  c.waypoint_tolerance_m = -0.01;
  ExpectRejected(c, "waypoint_tolerance_m", "-0.01");
  c = OneWaypoint();
  c.turn_in_place_threshold_rad = 4.0;
  ExpectRejected(c, "turn_in_place_threshold_rad", "4");
}

}  // namespace
}  // namespace totalsim::robot
