#pragma once
/// Plain configuration of the simulated world: physics, arena, beacons and obstacles.
/// SI units (m, s, rad), world frame W with Z up, the arena centred on the origin.
/// Each struct's Validate() throws std::invalid_argument naming the field, the value and the
/// allowed range; the scenario loader fills these same structs (no second copy of defaults).

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace totalsim::sim {

/// Physics stepping.
struct PhysicsParams {
  /// Fixed physics step (s); [1e-6, 0.02] (0 and negatives are reported against (0, 0.02]).
  double step_s = 0.001;
  double gravity_m_s2 = 9.81;   ///< gravity along -Z (m/s^2); [0, 100]
  int solver_iterations = 10;   ///< Bullet constraint solver iterations; [1, 1000]
  void Validate() const;
};

/// A static obstacle standing on the ground.
struct ObstacleConfig {
  enum class Type { kBox, kCylinder };
  Type type = Type::kCylinder;
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();  ///< centre on the ground (m)
  double radius_m = 0.1;                          ///< cylinder radius (m); (0, 100]
  Eigen::Vector2d size_m{0.2, 0.2};               ///< box footprint along its own x, y (m); (0, 100]
  double height_m = 0.5;                          ///< (m); (0, 100]
  double yaw_rad = 0.0;                           ///< box orientation about Z (rad)
  void Validate() const;
};

/// Most obstacles an arena may hold. Each ray of the sensor is tested against every obstacle
/// and Bullet refreshes every static body's bounds each step: at 10,000 pillars a simulated
/// second costs about 3.4 s of CPU with the default sensor (0.04 s with a handful).
inline constexpr std::size_t kMaxObstacles = 10000;

/// The walled rectangle the robot drives in, centred on the origin.
struct ArenaConfig {
  Eigen::Vector2d size_m{4.0, 4.0};  ///< inner size along x, y (m); each in (0, 1000]
  double wall_height_m = 0.3;        ///< (m); (0, 100]; 0 is not allowed (use a large arena)
  double wall_thickness_m = 0.05;    ///< (m); (0, 10]
  std::vector<ObstacleConfig> obstacles;  ///< at most kMaxObstacles
  void Validate() const;
};

/// A beacon: a vertical cylinder with an id that the sensor can tell apart.
struct BeaconConfig {
  int id = 0;                                     ///< unique, >= 0
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();  ///< axis position on the ground (m)
  double radius_m = 0.02;                         ///< (m); (0, 10]
  double height_m = 0.6;                          ///< (m); (0, 100]
  void Validate() const;
};

}  // namespace totalsim::sim
