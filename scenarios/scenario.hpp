#pragma once
/// A scenario: everything one `totalsim run` needs, as plain data. The YAML loader
/// (scenario_loader.hpp) fills these structs; their field initialisers are the defaults,
/// documented with units and ranges in scenarios/README.md. Later issues extend it
/// (sensor:, localization:, render:), never rename a key.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "localization/geometry.hpp"
#include "robot/robot_params.hpp"
#include "sim/world_config.hpp"

namespace totalsim::scenarios {

/// Pass criteria of a run (`expect:`); any subset. An absent criterion is not checked.
struct ExpectConfig {
  std::optional<double> position_rmse_m;         ///< estimate vs truth over the run (m); > 0
  std::optional<double> heading_rmse_deg;        ///< estimate vs truth over the run (deg); > 0
  std::optional<double> final_waypoint_error_m;  ///< true distance to the last waypoint at the end (m); > 0
  void Validate() const;
};

/// What the run writes.
struct OutputConfig {
  double sample_hz = 100.0;  ///< trajectory.csv / *.tum rows per simulated second; (0, physics rate]
  void Validate() const;
};

struct Scenario {
  std::string name = "unnamed";
  std::uint64_t seed = 1;   ///< every random stream derives from it; `--seed` overrides
  double duration_s = 60.0; ///< simulated time (s); (0, 1e6]
  sim::PhysicsParams physics;
  sim::ArenaConfig arena;
  std::vector<sim::BeaconConfig> beacons;  ///< three or more, unique ids
  robot::RobotParams robot;
  Pose2 start_W;            ///< initial pose of the robot base in W
  robot::ControllerParams controller;
  ExpectConfig expect;
  OutputConfig output;

  /// Validates every part and the cross-field rules (unique beacon ids, at least three beacons,
  /// start and waypoints inside the arena, sample rate not above the physics rate).
  void Validate() const;
};

}  // namespace totalsim::scenarios
