#include "render/scene.hpp"

#include <string>

#include "core/validation.hpp"

namespace totalsim::render {
namespace {

void RequireFinite2(const std::string& field, const Eigen::Vector2d& p) {
  RequireFinite(field + ".x", p.x());
  RequireFinite(field + ".y", p.y());
}

void RequireFinitePath(const std::string& field, const std::vector<Eigen::Vector2d>& path) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    RequireFinite2(field + "[" + std::to_string(i) + "]", path[i]);
  }
}

void RequireIntInRange(const std::string& field, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    throw ValidationError(field, field + ": " + std::to_string(value) + " is out of range [" +
                                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

}  // namespace

void RobotGeometry::Validate() const {
  RequireInRange("wheel_radius_m", wheel_radius_m, 0.0, 1.0, true);
  RequireInRange("wheel_base_m", wheel_base_m, 0.0, 5.0, true);
  RequireInRange("wheel_width_m", wheel_width_m, 0.0, 0.5, true);
  RequireInRange("chassis_size_m.x", chassis_size_m.x(), 0.0, 5.0, true);
  RequireInRange("chassis_size_m.y", chassis_size_m.y(), 0.0, 5.0, true);
  RequireInRange("chassis_size_m.z", chassis_size_m.z(), 0.0, 5.0, true);
  RequireInRange("chassis_clearance_m", chassis_clearance_m, 0.0, 1.0);
  RequireInRange("turret_radius_m", turret_radius_m, 0.0, 1.0, true);
  RequireInRange("turret_height_m", turret_height_m, 0.0, 1.0, true);
}

void SceneDescription::Validate() const {
  RequireInRange("arena.size_m.x", arena.size_m.x(), 0.0, 1000.0, true);
  RequireInRange("arena.size_m.y", arena.size_m.y(), 0.0, 1000.0, true);
  RequireInRange("arena.wall_height_m", arena.wall_height_m, 0.0, 100.0, true);
  RequireInRange("arena.wall_thickness_m", arena.wall_thickness_m, 0.0, 10.0, true);
  for (std::size_t i = 0; i < arena.obstacles.size(); ++i) {
    const ObstacleConfig& o = arena.obstacles[i];
    const std::string f = "arena.obstacles[" + std::to_string(i) + "]";
    RequireFinite2(f + ".p_W", o.p_W);
    RequireInRange(f + ".height_m", o.height_m, 0.0, 100.0, true);
    RequireFinite(f + ".yaw_rad", o.yaw_rad);
    if (o.type == ObstacleConfig::Type::kCylinder) {
      RequireInRange(f + ".radius_m", o.radius_m, 0.0, 100.0, true);
    } else {
      RequireInRange(f + ".size_m.x", o.size_m.x(), 0.0, 100.0, true);
      RequireInRange(f + ".size_m.y", o.size_m.y(), 0.0, 100.0, true);
    }
  }
  for (std::size_t i = 0; i < beacons.size(); ++i) {
    const std::string f = "beacons[" + std::to_string(i) + "]";
    RequireFinite2(f + ".p_W", beacons[i].p_W);
    RequireInRange(f + ".radius_m", beacons[i].radius_m, 0.0, 10.0, true);
    RequireInRange(f + ".height_m", beacons[i].height_m, 0.0, 100.0, true);
  }
  try {
    robot.Validate();
  } catch (const ValidationError& e) {
    throw e.Nested("robot");
  }
}

void FrameState::Validate() const {
  RequireFinite("time_s", time_s);
  RequireFinite2("X_WB.p", X_WB.p);
  RequireFinite("X_WB.theta", X_WB.theta);
  RequireFinitePath("truth_W", truth_W);
  for (std::size_t k = 0; k < truth_breaks.size(); ++k) {
    const std::size_t i = truth_breaks[k];
    if (i == 0 || i >= truth_W.size()) {
      throw ValidationError("truth_breaks[" + std::to_string(k) + "]",
                            "truth_breaks[" + std::to_string(k) + "]: " + std::to_string(i) +
                                " is out of range [1, " + std::to_string(truth_W.size()) +
                                ") (an index into truth_W)");
    }
  }
  RequireFinitePath("estimate_W", estimate_W);
  RequireFinitePath("odometry_W", odometry_W);
  RequireFinitePath("rejected_W", rejected_W);
  if (sensor_ray) {
    RequireFinite("sensor_ray.theta_BS_rad", sensor_ray->theta_BS_rad);
    RequireInRange("sensor_ray.length_m", sensor_ray->length_m, 0.0, 1000.0);
  }
}

void RenderOptions::Validate() const {
  RequireIntInRange("width", width, 16, 8192);
  RequireIntInRange("height", height, 16, 8192);
  if (view != View::kTop && view != View::kPerspective) {
    throw ValidationError("view", "view: " + std::to_string(static_cast<int>(view)) +
                                      " is not a View (kTop or kPerspective)");
  }
  if (msaa_samples != 0 && msaa_samples != 1 && msaa_samples != 2 && msaa_samples != 4 &&
      msaa_samples != 8) {
    throw ValidationError("msaa_samples", "msaa_samples: " + std::to_string(msaa_samples) +
                                              " is not one of 0, 1, 2, 4, 8");
  }
  RequireIntInRange("supersampling", supersampling, 1, 2);
  RequireFinite("azimuth_deg", azimuth_deg);
  RequireInRange("elevation_deg", elevation_deg, 5.0, 90.0);
  RequireInRange("fov_y_deg", fov_y_deg, 5.0, 120.0);
  RequireInRange("text_scale", text_scale, 0.25, 8.0);
}

}  // namespace totalsim::render
