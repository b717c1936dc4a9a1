#include "scenarios/scenario.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "localization/validation.hpp"

namespace totalsim::scenarios {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Runs validate() and re-throws its ValidationError one level down, under prefix.
template <typename F>
void Nested(const std::string& prefix, F&& validate) {
  try {
    validate();
  } catch (const ValidationError& e) {
    throw e.Nested(prefix);
  }
}

void RequirePositive(const std::string& field, const std::optional<double>& value) {
  if (value) RequireInRange(field, *value, 0.0, kInf, /*lo_open=*/true, /*hi_open=*/true);
}

std::string Point(const Eigen::Vector2d& p) {
  return "(" + detail::FormatValue(p.x()) + ", " + detail::FormatValue(p.y()) + ")";
}

/// Throws unless p lies inside the inner rectangle of the arena (walls excluded).
void RequireInsideArena(const std::string& field, const Eigen::Vector2d& p,
                        const sim::ArenaConfig& arena) {
  RequireFinite(field + ".x", p.x());
  RequireFinite(field + ".y", p.y());
  const Eigen::Vector2d half = 0.5 * arena.size_m;
  if (std::abs(p.x()) < half.x() && std::abs(p.y()) < half.y()) return;
  throw ValidationError(field, field + ": " + Point(p) + " is outside the arena, x in (" +
                                   detail::FormatValue(-half.x()) + ", " +
                                   detail::FormatValue(half.x()) + "), y in (" +
                                   detail::FormatValue(-half.y()) + ", " +
                                   detail::FormatValue(half.y()) + ")");
}

}  // namespace

void ExpectConfig::Validate() const {
  RequirePositive("position_rmse_m", position_rmse_m);
  RequirePositive("heading_rmse_deg", heading_rmse_deg);
  RequirePositive("final_waypoint_error_m", final_waypoint_error_m);
}

void OutputConfig::Validate() const {
  RequireInRange("sample_hz", sample_hz, 0.0, 1e6, /*lo_open=*/true);
}

void Scenario::Validate() const {
  if (name.empty()) throw ValidationError("name", "name: must not be empty");
  RequireInRange("duration_s", duration_s, 0.0, 1e6, /*lo_open=*/true);
  Nested("physics", [&] { physics.Validate(); });
  if (duration_s < physics.step_s) {
    throw ValidationError("duration_s", "duration_s: " + detail::FormatValue(duration_s) +
                                            " is shorter than one physics step (" +
                                            detail::FormatValue(physics.step_s) + " s)");
  }
  Nested("arena", [&] { arena.Validate(); });

  if (beacons.size() < 3) {
    throw ValidationError("beacons", "beacons: " + std::to_string(beacons.size()) +
                                         " given, at least 3 are required");
  }
  std::map<int, std::size_t> first_with_id;
  for (std::size_t i = 0; i < beacons.size(); ++i) {
    const std::string prefix = "beacons[" + std::to_string(i) + "]";
    Nested(prefix, [&] { beacons[i].Validate(); });
    const auto [it, inserted] = first_with_id.emplace(beacons[i].id, i);
    if (!inserted) {
      throw ValidationError(prefix + ".id", prefix + ".id: " + std::to_string(beacons[i].id) +
                                                " is already the id of beacons[" +
                                                std::to_string(it->second) +
                                                "]; ids must be unique");
    }
  }

  Nested("robot", [&] { robot.Validate(); });
  RequireFinite("robot.start.theta_deg", start_W.theta);
  RequireInsideArena("robot.start", start_W.p, arena);

  Nested("controller", [&] { controller.Validate(); });
  if (controller.waypoints_W.empty()) {
    throw ValidationError("controller.waypoints",
                          "controller.waypoints: at least one waypoint is required");
  }
  for (std::size_t i = 0; i < controller.waypoints_W.size(); ++i) {
    RequireInsideArena("controller.waypoints[" + std::to_string(i) + "]", controller.waypoints_W[i],
                       arena);
  }

  Nested("expect", [&] { expect.Validate(); });
  Nested("output", [&] { output.Validate(); });
  const double physics_hz = 1.0 / physics.step_s;
  if (output.sample_hz > physics_hz * (1.0 + 1e-12)) {
    throw ValidationError("output.sample_hz",
                          "output.sample_hz: " + detail::FormatValue(output.sample_hz) +
                              " is out of range (0, " + detail::FormatValue(physics_hz) +
                              "] (at most the physics rate 1/physics.step_s)");
  }
}

}  // namespace totalsim::scenarios
