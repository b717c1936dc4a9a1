#include "robot/waypoint_follower.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry.hpp"

namespace totalsim::robot {
namespace {

constexpr double kDt = 0.01;  // control tick of the kinematic stand-in (s)

// Ideal unicycle: integrates the command exactly as a perfect robot would.
void Integrate(Pose2& x, const Twist& u) {
  x.p += u.v_m_s * kDt * Eigen::Vector2d(std::cos(x.theta), std::sin(x.theta));
  x.theta = WrapToPi(x.theta + u.omega_rad_s * kDt);
}

ControllerParams Square() {
  ControllerParams c;
  c.waypoints_W = {{1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}, {0.0, 0.0}};
  return c;
}

TEST(WaypointFollowerTest, DrivesThroughEveryWaypointAndFinishes) {
  WaypointFollower follower(Square());
  Pose2 x;
  int reached = 0;
  std::size_t last_target = 0;
  for (int i = 0; i < 5000 && !follower.finished(); ++i) {
    Integrate(x, follower.Update(x));
    if (follower.target_index() != last_target) {
      ++reached;
      last_target = follower.target_index();
    }
  }
  ASSERT_TRUE(follower.finished());
  EXPECT_EQ(reached, 3);
  EXPECT_LT(x.p.norm(), Square().waypoint_tolerance_m);
  const Twist stop = follower.Update(x);
  EXPECT_EQ(stop.v_m_s, 0.0);
  EXPECT_EQ(stop.omega_rad_s, 0.0);
}

TEST(WaypointFollowerTest, TurnsInPlaceWhenTheWaypointIsBehind) {
  WaypointFollower follower(Square());
  Pose2 x;
  x.theta = kPi;  // facing away from (1, 0)
  const Twist u = follower.Update(x);
  EXPECT_EQ(u.v_m_s, 0.0);
  EXPECT_DOUBLE_EQ(std::abs(u.omega_rad_s), Square().max_turn_rate_rad_s);
}

TEST(WaypointFollowerTest, SlowsDownNearTheLastWaypointOnly) {
  ControllerParams c;
  c.waypoints_W = {{0.1, 0.0}};
  WaypointFollower near_end(c);
  EXPECT_NEAR(near_end.Update(Pose2{}).v_m_s, c.speed_m_s * 0.1 / c.approach_distance_m, 1e-12);
  c.waypoints_W = {{0.1, 0.0}, {5.0, 0.0}};
  WaypointFollower midway(c);
  EXPECT_DOUBLE_EQ(midway.Update(Pose2{}).v_m_s, c.speed_m_s);
}

TEST(WaypointFollowerTest, LoopModeNeverFinishes) {
  ControllerParams c = Square();
  c.loop = true;
  WaypointFollower follower(c);
  Pose2 x;
  for (int i = 0; i < 6000; ++i) Integrate(x, follower.Update(x));
  EXPECT_FALSE(follower.finished());
  EXPECT_GE(follower.laps_completed(), 2);
}

}  // namespace
}  // namespace totalsim::robot
