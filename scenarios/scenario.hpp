#pragma once
/// A scenario: everything one `totalsim run` needs, as plain data. The YAML loader
/// (scenario_loader.hpp) fills these structs; their field initialisers are the defaults,
/// documented with units and ranges in scenarios/README.md. Later issues extend it
/// (sensor:, localization:, render:), never rename a key.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "localization/beacon_localizer.hpp"
#include "localization/geometry.hpp"
#include "robot/robot_params.hpp"
#include "scenarios/render_config.hpp"
#include "sensor/sensor_params.hpp"
#include "sim/world_config.hpp"

namespace totalsim::scenarios {

/// Most beacons a scenario may have. The localizer tries every pair of fresh bearings with each
/// new one, so a simulated second costs about n^3 triangulations: 0.3 s of CPU at 32 beacons,
/// 1.8 s at 64, 15 s at 128 (and 10,000 would never finish).
inline constexpr std::size_t kMaxBeacons = 64;
/// Most physics steps of a run (duration_s / physics.step_s): 1e9, i.e. 1e6 s at the default
/// 1 ms step (about 11 h of CPU for the default scene).
inline constexpr double kMaxSteps = 1e9;
/// Most rays the sensor casts per simulated second (rays_per_rev * rotation_hz): 1e7, 280 times
/// the default sensor.
inline constexpr double kMaxRaysPerSecond = 1e7;
/// Most pictures of each kind a run may draw: render.snapshots entries and render.every_s
/// snapshots (10,000 each), render.frames.every_s frames (100,000: 55 min of video at 30 fps).
inline constexpr double kMaxSnapshots = 1e4;
inline constexpr double kMaxFrames = 1e5;

/// Largest |x| or |y| of a beacon or obstacle position (m): 10 km, the sensor's longest range
/// (the arena is at most 1 km wide; a beacon beyond a low wall may still be seen).
inline constexpr double kMaxCoordinate = 1e4;
/// Longest scenario name (bytes of UTF-8 without control characters).
inline constexpr std::size_t kMaxNameBytes = 256;

/// Pass criteria of a run (`expect:`); any subset. An absent criterion is not checked.
struct ExpectConfig {
  std::optional<double> position_rmse_m;         ///< estimate vs truth over the run (m); > 0
  std::optional<double> heading_rmse_deg;        ///< estimate vs truth over the run (deg); > 0
  std::optional<double> final_waypoint_error_m;  ///< true distance to the last waypoint at the end (m); > 0
  std::optional<double> final_position_error_m;  ///< estimate vs truth at the last sample (m); > 0
  std::optional<double> final_heading_error_deg;  ///< estimate vs truth at the end (deg); > 0
  std::optional<double> fix_position_rmse_m;      ///< raw ToTal fixes vs truth (m); > 0
  std::optional<double> fix_heading_rmse_deg;     ///< raw ToTal fixes vs truth (deg); > 0
  std::optional<double> min_fixes_accepted;       ///< at least this many fixes fused; > 0
  std::optional<double> kidnap_recovery_s;        ///< time to recover from the kidnap (s); > 0
  void Validate() const;
};

/// What the run writes.
struct OutputConfig {
  double sample_hz = 100.0;  ///< trajectory.csv / *.tum rows per simulated second; [0.001, physics rate]
  void Validate() const;
};

/// A kidnapped robot (`kidnap:`): at t_s the true robot is moved to `to_W` at rest. The
/// odometry is not told; the sensor restarts its scan (a pass under way is dropped).
struct KidnapConfig {
  double t_s = 0.0;  ///< when (s); (0, duration_s)
  Pose2 to_W;        ///< where to, in W; inside the arena; heading in [-360, 360] deg
};

struct Scenario {
  std::string name = "unnamed";  ///< 1 to kMaxNameBytes bytes of UTF-8, no control characters
  std::uint64_t seed = 1;   ///< every random stream derives from it; `--seed` overrides
  double duration_s = 60.0; ///< simulated time (s); (0, 1e6]
  sim::PhysicsParams physics;
  sim::ArenaConfig arena;
  /// Three to kMaxBeacons, unique ids, x and y within kMaxCoordinate.
  std::vector<sim::BeaconConfig> beacons;
  robot::RobotParams robot;
  Pose2 start_W;            ///< initial pose of the robot base in W; heading in [-360, 360] deg
  robot::ControllerParams controller;
  ExpectConfig expect;
  OutputConfig output;
  /// The rotating beacon sensor (`sensor:`); absent: no sensor, the estimate is the odometry.
  std::optional<sensor::SensorParams> sensor;
  /// The beacon localizer fed by the sensor (`localization:`); used only with a sensor.
  /// initial_pose_W is overwritten with start_W by the run.
  localization::LocalizerParams localization;
  /// localization.bearing_noise_std when the file gives it (rad); absent: derived from the
  /// sensor by AssumedBearingNoiseStd().
  std::optional<double> localization_bearing_noise_std;
  std::optional<KidnapConfig> kidnap;
  RenderConfig render;  ///< pictures of the run (`render:`); times within duration_s

  /// Validates every part and the cross-field rules (unique beacon ids, three to kMaxBeacons
  /// beacons, obstacle and beacon positions within kMaxCoordinate, start and waypoints inside the arena, sample
  /// rate not above the physics rate) and the limits that bound a run's time and memory
  /// (kMaxSteps, kMaxRaysPerSecond, kMaxSnapshots, kMaxFrames).
  void Validate() const;
};

/// Every field of the scenario as text, doubles as exact hexadecimal floats: two scenarios
/// are equal exactly when their fingerprints are (round-trip checks of the loader).
std::string ScenarioFingerprint(const Scenario& scenario);

}  // namespace totalsim::scenarios
