#include "render/example_scene.hpp"

#include <cmath>
#include <cstdio>

namespace totalsim::render {
namespace {

constexpr double kSpeed_m_s = 0.2;
constexpr double kHalfSide_m = 1.0;
constexpr double kSample_s = 0.1;

/// The true pose on the square (counter-clockwise from (1, -1)), corners rounded with a
/// 0.15 m radius as a waypoint follower would.
Pose2 SquarePose(double t) {
  constexpr double kR = 0.15;
  const double straight = 2.0 * kHalfSide_m - 2.0 * kR;
  const double arc = kPi / 2.0 * kR;
  const double side = straight + arc;
  const double perimeter = 4.0 * side;
  double s = std::fmod(t * kSpeed_m_s, perimeter);
  const int k = static_cast<int>(s / side);
  s -= k * side;
  const double heading0 = kPi / 2.0 * (k + 1);
  const Eigen::Vector2d dir(std::cos(heading0), std::sin(heading0));
  const Eigen::Vector2d left(-dir.y(), dir.x());
  // Start of side k: corner k of the square, moved along the side by the corner radius.
  const Eigen::Vector2d corners[4] = {{1, -1}, {1, 1}, {-1, 1}, {-1, -1}};
  const Eigen::Vector2d start = corners[k] * kHalfSide_m + dir * kR;
  Pose2 pose;
  if (s < straight) {
    pose.p = start + dir * s;
    pose.theta = heading0;
  } else {
    const double a = (s - straight) / kR;
    const Eigen::Vector2d centre = start + dir * straight + left * kR;
    pose.p = centre - left * kR * std::cos(a) + dir * kR * std::sin(a);
    pose.theta = heading0 + a;
  }
  pose.theta = WrapToPi(pose.theta);
  return pose;
}

}  // namespace

SceneDescription SquareLoopScene() {
  SceneDescription scene;
  scene.arena.size_m = {4.0, 4.0};
  scene.arena.wall_height_m = 0.3;
  scene.arena.wall_thickness_m = 0.05;
  ObstacleConfig box;
  box.type = ObstacleConfig::Type::kBox;
  box.p_W = {1.45, 1.45};
  box.size_m = {0.4, 0.25};
  box.height_m = 0.35;
  box.yaw_rad = 0.5;
  ObstacleConfig cylinder;
  cylinder.type = ObstacleConfig::Type::kCylinder;
  cylinder.p_W = {-1.5, -1.45};
  cylinder.radius_m = 0.15;
  cylinder.height_m = 0.4;
  scene.arena.obstacles = {box, cylinder};
  const Eigen::Vector2d beacons[3] = {{0.0, 1.0}, {-0.866, -0.5}, {0.866, -0.5}};
  for (int i = 0; i < 3; ++i) {
    BeaconConfig b;
    b.id = i + 1;
    b.p_W = beacons[i];
    scene.beacons.push_back(b);
  }
  return scene;
}

FrameState SquareLoopFrame(double time_s) {
  FrameState frame;
  frame.time_s = time_s;
  frame.title = "square_loop";
  const int n = static_cast<int>(time_s / kSample_s);
  Eigen::Vector2d odo = SquarePose(0.0).p;
  double odo_heading_error = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = i * kSample_s;
    const Pose2 x = SquarePose(t);
    frame.truth_W.push_back(x.p);
    // Deterministic "noise": a few incommensurate sines, 1-2 cm.
    const Eigen::Vector2d e(0.012 * std::sin(1.7 * t) + 0.006 * std::sin(5.3 * t + 1.0),
                            0.010 * std::cos(1.3 * t) + 0.006 * std::sin(4.1 * t));
    if (i % 2 == 0) frame.estimate_W.push_back(x.p + e);
    // Odometry: integrates the true motion with a slow heading drift.
    if (i > 0) {
      const Eigen::Vector2d step = x.p - SquarePose(t - kSample_s).p;
      odo_heading_error += 0.0009;
      const double c = std::cos(odo_heading_error);
      const double s = std::sin(odo_heading_error);
      odo += Eigen::Vector2d(c * step.x() - s * step.y(), s * step.x() + c * step.y()) * 1.01;
    }
    frame.odometry_W.push_back(odo);
  }
  frame.X_WB = SquarePose(time_s);
  frame.sensor_ray = SensorRay{1.1, 1.2};
  frame.rejected_W = {{0.45, -0.95}, {-1.2, 0.55}, {1.15, 0.35}};
  char line[96];
  std::snprintf(line, sizeof(line), "position RMSE  %.1f mm", 9.4);
  frame.text_lines.push_back(line);
  std::snprintf(line, sizeof(line), "heading RMSE  %.2f\u00b0", 0.31);
  frame.text_lines.push_back(line);
  frame.text_lines.push_back("fixes  " + std::to_string(frame.estimate_W.size()) + " (3 rejected)");
  return frame;
}

}  // namespace totalsim::render
