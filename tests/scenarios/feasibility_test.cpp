#include "scenarios/feasibility.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/validation.hpp"
#include "robot/robot.hpp"
#include "scenarios/loader_support.hpp"
#include "scenarios/scenario_loader.hpp"
#include "sim/world.hpp"

namespace totalsim::scenarios {
namespace {

using ::testing::HasSubstr;
using testing::LoadError;
using ::testing::StartsWith;

/// Closed-form geometry below is exact to rounding; 1e-12 m is far below any physical length.
constexpr double kGeomTol = 1e-12;

/// The smallest valid scenario (loader_support.hpp). Line numbers matter.
const char* const kBase = testing::kMinimalScenario;

TEST(FeasibilityTest, FootprintOfTheDefaultRobotMatchesDiffDriveBody) {
  // Chassis 0.30 x 0.24 from x = -0.225 to 0.075 (axle a quarter length behind the front);
  // wheel spheres of radius 0.05 centred at y = +-0.15 reach y = +-0.2.
  const robot::RobotParams robot;
  const Eigen::Vector4d at_origin = Bounds(FootprintAt(robot, Pose2{}));
  EXPECT_NEAR(at_origin[0], -0.225, kGeomTol);
  EXPECT_NEAR(at_origin[1], -0.2, kGeomTol);
  EXPECT_NEAR(at_origin[2], 0.075, kGeomTol);
  EXPECT_NEAR(at_origin[3], 0.2, kGeomTol);
  // Turned by 90 deg about B at (1, 2): forward is +y.
  const Eigen::Vector4d turned = Bounds(FootprintAt(robot, {{1.0, 2.0}, kPi / 2}));
  EXPECT_NEAR(turned[0], 0.8, kGeomTol);
  EXPECT_NEAR(turned[1], 2.0 - 0.225, kGeomTol);
  EXPECT_NEAR(turned[2], 1.2, kGeomTol);
  EXPECT_NEAR(turned[3], 2.075, kGeomTol);
}

/// How far the Bullet robot, placed at rest at X_WB in a 4 m arena with three distant beacons,
/// is moved in 0.2 s with its wheels held still (m).
double PushedBy(const Pose2& X_WB) {
  const sim::PhysicsParams physics;
  const ArenaConfig arena;
  std::vector<BeaconConfig> beacons(3);
  for (int i = 0; i < 3; ++i) {
    beacons[static_cast<std::size_t>(i)].id = i + 1;
    beacons[static_cast<std::size_t>(i)].p_W = {-10.0 + 10.0 * i, 10.0};
  }
  sim::World world(physics, arena, beacons);
  robot::Robot robot(world, robot::RobotParams{}, X_WB, 1);
  robot.SetCommand(0.0, 0.0);
  for (int i = 0; i < 200; ++i) robot.Step();
  return (robot.TruePose().p - X_WB.p).norm();
}

TEST(FeasibilityTest, FootprintIsWhatTheWallsOfTheSimulationHit) {
  // The chassis front is 0.075 m ahead of B, the wheel spheres reach 0.2 m to the side: 2 mm
  // clear of the wall at 2 m the robot rests; 1 cm into it, Bullet pushes it out.
  const robot::RobotParams robot;
  const ArenaConfig arena;
  const std::vector<BeaconConfig> beacons;
  const FootprintChecker checker(robot, arena, beacons);
  // Millimetres: far above the settling of a robot at rest, far below a push out of a wall.
  constexpr double kAtRest_m = 1e-4;
  constexpr double kPushed_m = 2e-3;
  for (const auto& [clear, into] :
       {std::pair<Pose2, Pose2>{{{2.0 - 0.075 - 0.002, 0.0}, 0.0},
                                {{2.0 - 0.075 + 0.01, 0.0}, 0.0}},
        {{{0.0, 2.0 - 0.2 - 0.002}, 0.0}, {{0.0, 2.0 - 0.2 + 0.01}, 0.0}}}) {
    EXPECT_FALSE(checker.Conflict(clear).has_value());
    EXPECT_LT(PushedBy(clear), kAtRest_m) << clear.p.transpose();
    EXPECT_TRUE(checker.Conflict(into).has_value());
    EXPECT_GT(PushedBy(into), kPushed_m) << into.p.transpose();
  }
}

TEST(FeasibilityTest, RectanglesOverlapBySeparatingAxes) {
  const OrientedRect square{{0.0, 0.0}, {0.5, 0.5}, 0.0};
  EXPECT_TRUE(Overlaps(square, OrientedRect{{0.999, 0.0}, {0.5, 0.5}, 0.0}));
  EXPECT_FALSE(Overlaps(square, OrientedRect{{1.0, 0.0}, {0.5, 0.5}, 0.0})) << "touching";
  // A diamond (the square turned 45 deg) on the diagonal touches the square's corner region
  // when its edge reaches the corner: centre (d, d) with 2d/sqrt(2) - 0.5 = 1/sqrt(2), i.e.
  // d = (1 + 1/sqrt(2)) / 2 = 0.8536. Their bounding boxes overlap well beyond that.
  const double d_touch = 0.5 * (1.0 + 1.0 / std::sqrt(2.0));
  EXPECT_TRUE(
      Overlaps(square, OrientedRect{{d_touch - 1e-3, d_touch - 1e-3}, {0.5, 0.5}, kPi / 4}));
  EXPECT_FALSE(
      Overlaps(square, OrientedRect{{d_touch + 1e-3, d_touch + 1e-3}, {0.5, 0.5}, kPi / 4}));
  EXPECT_FALSE(
      Overlaps(OrientedRect{{d_touch + 1e-3, d_touch + 1e-3}, {0.5, 0.5}, kPi / 4}, square));
}

TEST(FeasibilityTest, RectangleAndDisc) {
  const OrientedRect square{{0.0, 0.0}, {0.5, 0.5}, 0.0};
  EXPECT_TRUE(Overlaps(square, Disc{{0.59, 0.0}, 0.1}));
  EXPECT_FALSE(Overlaps(square, Disc{{0.6, 0.0}, 0.1})) << "touching";
  // Near the corner (0.5, 0.5) the distance is to the corner: 0.07 * sqrt(2) = 0.099 < 0.1.
  EXPECT_TRUE(Overlaps(square, Disc{{0.57, 0.57}, 0.1}));
  EXPECT_FALSE(Overlaps(square, Disc{{0.571, 0.571}, 0.1}));
  // Turned 45 deg, the corner points along +x at 0.5 * sqrt(2) = 0.7071.
  const OrientedRect diamond{{0.0, 0.0}, {0.5, 0.5}, kPi / 4};
  EXPECT_TRUE(Overlaps(diamond, Disc{{0.80, 0.0}, 0.1}));
  EXPECT_FALSE(Overlaps(diamond, Disc{{0.81, 0.0}, 0.1}));
  EXPECT_TRUE(Overlaps(Disc{{0.0, 0.0}, 1.0}, Disc{{1.999, 0.0}, 1.0}));
  EXPECT_FALSE(Overlaps(Disc{{0.0, 0.0}, 1.0}, Disc{{2.0, 0.0}, 1.0}));
  EXPECT_TRUE(Overlaps(Disc{{1.0, 2.0}, 1e-12}, Disc{{1.0, 2.0}, 1e-12})) << "coincident";
}

TEST(FeasibilityTest, ArrivalHeadingsFollowTheRoute) {
  const Pose2 start{{0.0, 0.0}, 0.3};
  const std::vector<Eigen::Vector2d> route = {{1.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}};
  const std::vector<double> open = ArrivalHeadings(start, route, /*loop=*/false);
  ASSERT_EQ(open.size(), 3u);
  EXPECT_DOUBLE_EQ(open[0], 0.0);
  EXPECT_DOUBLE_EQ(open[1], 0.0) << "a zero-length segment keeps the heading";
  EXPECT_DOUBLE_EQ(open[2], kPi / 2);
  const std::vector<double> looped = ArrivalHeadings(start, route, /*loop=*/true);
  ASSERT_EQ(looped.size(), 4u);
  EXPECT_DOUBLE_EQ(looped[3], -kPi / 2) << "the first waypoint again, from the last";
  EXPECT_DOUBLE_EQ(ArrivalHeadings(start, {{0.0, 0.0}}, false)[0], 0.3)
      << "a waypoint at the start keeps the start heading";
}

TEST(FeasibilityTest, StartThroughTheWall) {
  // The case: x = 1.99 in a 4 m arena; the chassis front reaches 1.99 + 0.075.
  EXPECT_EQ(LoadError(std::string(kBase) + "robot:\n  start: {x: 1.99, y: 0}\n"),
            "x.yaml:8: robot.start: the robot's footprint at (1.99, 0), heading 0 deg, reaches "
            "x = 2.065 m, through the wall at x = 2 (chassis 0.3 x 0.24 m with wheels)");
  // Facing -x, the rear (0.225 m behind B) points to the wall.
  EXPECT_EQ(LoadError(std::string(kBase) + "robot:\n  start: {x: 1.7, y: 0, theta_deg: 180}\n"),
            "");
  EXPECT_THAT(LoadError(std::string(kBase) + "robot:\n  start: {x: 1.8, y: 0, theta_deg: 180}\n"),
              HasSubstr("heading 180 deg, reaches x = 2.025 m, through the wall at x = 2"));
  // Sideways the wheel spheres reach 0.2 m: y = -1.85 is too close to the wall at y = -2.
  EXPECT_THAT(LoadError(std::string(kBase) + "robot:\n  start: {x: 0, y: -1.85}\n"),
              HasSubstr("reaches y = -2.05 m, through the wall at y = -2"));
  EXPECT_EQ(LoadError(std::string(kBase) + "robot:\n  start: {x: 0, y: -1.8}\n"), "")
      << "touching the wall is allowed";
}

TEST(FeasibilityTest, StartOnABeaconOrInAnObstacle) {
  EXPECT_EQ(LoadError(std::string(kBase) + "robot:\n  start: {x: 0, y: 0.9}\n"),
            "x.yaml:8: robot.start: the robot's footprint at (0, 0.9), heading 0 deg, overlaps "
            "beacon 1 (beacons[0] at (0, 1), radius 0.02 m) (chassis 0.3 x 0.24 m with wheels)");
  EXPECT_EQ(LoadError(std::string(kBase) +
                      "arena:\n"                                                   // 7
                      "  obstacles:\n"                                             // 8
                      "    - {type: cylinder, position: [-1, 1]}\n"                // 9
                      "    - {type: box, position: [1, 0], size_m: [0.4, 0.2]}\n"  // 10
                      "robot:\n"                                                   // 11
                      "  start: {x: 1, y: 0}\n"),                                  // 12
            "x.yaml:12: robot.start: the robot's footprint at (1, 0), heading 0 deg, overlaps "
            "arena.obstacles[1] (box at (1, 0), 0.4 x 0.2 m, yaw 0 deg) (chassis 0.3 x 0.24 m "
            "with wheels)");
}

TEST(FeasibilityTest, KidnapIntoAPillar) {
  const std::string yaml = std::string(kBase) +
                           "arena:\n  obstacles:\n    - {type: cylinder, position: [-1, 0], "
                           "radius_m: 0.15}\n"
                           "kidnap: {t_s: 1, x: -0.9, y: 0.1}\n";  // line 10
  EXPECT_THAT(LoadError(yaml),
              StartsWith("x.yaml:10: kidnap: the target: the robot's footprint at (-0.9, 0.1), "
                         "heading 0 deg, overlaps arena.obstacles[0] (cylinder at (-1, 0), "
                         "radius 0.15 m)"));
  EXPECT_EQ(LoadError(yaml, {{"kidnap.x", "-0.5"}}), "");
}

TEST(FeasibilityTest, BeaconsOneCentimetreApart) {
  const std::string yaml =
      "beacons:\n"                              // 1
      "  - {id: 1, position: [0.0, 1.0]}\n"     // 2
      "  - {id: 2, position: [0.01, 1.0]}\n"    // 3
      "  - {id: 3, position: [0.866, -0.5]}\n"  // 4
      "controller:\n"                           // 5
      "  waypoints: [[1.0, -1.0]]\n";           // 6
  EXPECT_EQ(LoadError(yaml),
            "x.yaml:3: beacons[1].position: beacon 2 at (0.01, 1), radius 0.02 m, overlaps "
            "beacon 1 (beacons[0] at (0, 1), radius 0.02 m): centres 0.01 m apart, less than "
            "the sum of the radii (0.04 m)");
  // Coincident beacons are the extreme case, with file:line too.
  EXPECT_THAT(LoadError(yaml, {{"beacons[1].position", "[0.0, 1.0]"}}),
              StartsWith("x.yaml (--set beacons[1].position=[0.0, 1.0]): beacons[1].position: "
                         "beacon 2 at (0, 1), radius 0.02 m, overlaps beacon 1"));
  EXPECT_EQ(LoadError(yaml, {{"beacons[1].position", "[0.04, 1.0]"}}), "") << "touching";
}

TEST(FeasibilityTest, BeaconInsideAnObstacle) {
  EXPECT_EQ(LoadError(std::string(kBase) +
                      "arena:\n  obstacles:\n    - {type: box, position: [0, 1.05], size_m: "
                      "[0.5, 0.1], yaw_deg: 90}\n"),
            "x.yaml:2: beacons[0].position: beacon 1 at (0, 1), radius 0.02 m, overlaps "
            "arena.obstacles[0] (box at (0, 1.05), 0.5 x 0.1 m, yaw 90 deg)");
  // Outside the arena and beyond the wall is fine for a beacon.
  EXPECT_EQ(LoadError(std::string(kBase), {{"beacons[0].position", "[0, 2.01]"}}), "");
}

TEST(FeasibilityTest, WaypointsTheRobotCannotStandOn) {
  // Beacons outside the 4 m arena, out of the way.
  const std::string head =
      "beacons:\n  - {id: 1, position: [0, 3]}\n  - {id: 2, position: [-3, -2]}\n"
      "  - {id: 3, position: [3, -2]}\n";
  // Arriving at (1.9, 0) heading 0 the front reaches 1.975: fine. Arriving at (1.9, 0) from
  // (1.9, 1), heading -90 deg, the wheel spheres reach x = 2.1.
  EXPECT_EQ(LoadError(head + "controller:\n  waypoints: [[1.9, 0]]\n"), "");
  EXPECT_EQ(LoadError(head + "controller:\n  waypoints: [[1.7, 1], [1.9, 1], [1.9, 0]]\n"),
            "x.yaml:6: controller.waypoints[2]: arriving from controller.waypoints[1], the "
            "robot's footprint at (1.9, 0), heading -90 deg, reaches x = 2.1 m, through the wall "
            "at x = 2 (chassis 0.3 x 0.24 m with wheels)");
  // A pillar behind the first waypoint is hit only when the loop comes back to it heading
  // +90 deg (rear 0.225 m behind): from the start it arrives heading 0 (y within +-0.2).
  const std::string route = head +
                            "arena:\n  obstacles: [{type: cylinder, position: [1.7, -0.27], "
                            "radius_m: 0.05}]\n"
                            "robot: {start: {x: -1, y: 0}}\n"
                            "controller:\n  waypoints: [[1.7, 0], [1.7, -1]]\n";
  EXPECT_EQ(LoadError(route), "");
  EXPECT_THAT(LoadError(route, {{"controller.loop", "true"}}),
              HasSubstr("controller.waypoints[0]: arriving from controller.waypoints[1], the "
                        "robot's footprint at (1.7, 0), heading 90 deg, overlaps "
                        "arena.obstacles[0]"));
}

TEST(FeasibilityTest, CheckerFindsTheFirstObstacleAmongMany) {
  robot::RobotParams robot;
  ArenaConfig arena;
  arena.size_m = {100.0, 100.0};
  for (int i = 0; i < 200; ++i) {
    ObstacleConfig o;
    o.p_W = {-40.0 + 0.4 * i, 10.0};
    arena.obstacles.push_back(o);
  }
  arena.obstacles[150].p_W = {5.0, 0.3};  // reaches y = 0.2 at x = 5 (radius 0.1)
  arena.obstacles[170].p_W = {5.0, -0.25};
  const std::vector<BeaconConfig> beacons;
  const FootprintChecker checker(robot, arena, beacons);
  EXPECT_FALSE(checker.Conflict({{0.0, 0.0}, 0.0}).has_value());
  const auto why = checker.Conflict({{5.0, 0.0}, 0.0});
  ASSERT_TRUE(why.has_value());
  EXPECT_THAT(*why, HasSubstr("overlaps arena.obstacles[170] (cylinder at (5, -0.25)"));
  EXPECT_EQ(checker.ObstacleOverlapping(Disc{{5.0, 0.25}, 0.1}), std::optional<std::size_t>(150));
}

TEST(FeasibilityTest, CrowdedScenesAreBounded) {
  // 100 pillars just beside the route: every pose needs an exact test against each of them.
  robot::RobotParams robot;
  ArenaConfig arena;
  for (int i = 0; i < 100; ++i) {
    ObstacleConfig o;
    o.p_W = {1e-6 * i, 0.35};  // 0.05 m clear of the wheel spheres at y = 0.2
    arena.obstacles.push_back(o);
  }
  const std::vector<BeaconConfig> beacons;
  const FootprintChecker checker(robot, arena, beacons, /*max_tests=*/250);
  EXPECT_FALSE(checker.Conflict({{0.0, 0.0}, 0.0}).has_value());
  EXPECT_FALSE(checker.Conflict({{1e-3, 0.0}, 0.0}).has_value());
  try {
    checker.Conflict({{2e-3, 0.0}, 0.0});
    ADD_FAILURE() << "300 tests passed a budget of 250";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "arena.obstacles");
    EXPECT_THAT(e.what(), HasSubstr("too crowded to check the robot's footprint: more than 250"));
  }
}

}  // namespace
}  // namespace totalsim::scenarios
