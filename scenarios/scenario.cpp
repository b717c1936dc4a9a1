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

/// The sensor:, localization: and kidnap: sections and their cross-field rules.
void ValidateSensing(const Scenario& s) {
  if (s.sensor) {
    Nested("sensor", [&] {
      s.sensor->Validate();
      s.sensor->ValidateAgainst(s.beacons);
    });
  }
  if (s.localization_bearing_noise_std) {
    // Checked in the unit of the key; the localizer's own bound is 0.5 rad.
    RequireInRange("localization.bearing_noise_std_deg",
                   RadToDeg(*s.localization_bearing_noise_std), 0.0, RadToDeg(0.5));
  }
  Nested("localization", [&] { s.localization.Validate(); });
  // The localizer interpolates odometry back to the oldest bearing of a triplet.
  const double buffer_s = s.localization.odometry_buffer_capacity * s.physics.step_s;
  if (buffer_s < s.localization.max_bearing_age_s) {
    throw ValidationError("localization.odometry_buffer_capacity",
                          "localization.odometry_buffer_capacity: " +
                              std::to_string(s.localization.odometry_buffer_capacity) +
                              " samples cover " + detail::FormatValue(buffer_s) +
                              " s at the physics rate, less than max_bearing_age_s (" +
                              detail::FormatValue(s.localization.max_bearing_age_s) + " s)");
  }
  if (!s.sensor) {
    const char* needs = s.expect.fix_position_rmse_m    ? "expect.fix_position_rmse_m"
                        : s.expect.fix_heading_rmse_deg ? "expect.fix_heading_rmse_deg"
                        : s.expect.min_fixes_accepted   ? "expect.min_fixes_accepted"
                                                        : nullptr;
    if (needs) {
      throw ValidationError(
          needs, std::string(needs) + ": needs a sensor: section (no fixes without one)");
    }
  }
  if (s.kidnap) {
    RequireInRange("kidnap.t_s", s.kidnap->t_s, 0.0, s.duration_s, /*lo_open=*/true,
                   /*hi_open=*/true);
    RequireFinite("kidnap.theta_deg", s.kidnap->to_W.theta);
    RequireInsideArena("kidnap", s.kidnap->to_W.p, s.arena);
  } else if (s.expect.kidnap_recovery_s) {
    throw ValidationError("expect.kidnap_recovery_s",
                          "expect.kidnap_recovery_s: needs a kidnap: section");
  }
}

}  // namespace

void ExpectConfig::Validate() const {
  RequirePositive("position_rmse_m", position_rmse_m);
  RequirePositive("heading_rmse_deg", heading_rmse_deg);
  RequirePositive("final_waypoint_error_m", final_waypoint_error_m);
  RequirePositive("final_position_error_m", final_position_error_m);
  RequirePositive("final_heading_error_deg", final_heading_error_deg);
  RequirePositive("fix_position_rmse_m", fix_position_rmse_m);
  RequirePositive("fix_heading_rmse_deg", fix_heading_rmse_deg);
  RequirePositive("min_fixes_accepted", min_fixes_accepted);
  RequirePositive("kidnap_recovery_s", kidnap_recovery_s);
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
  ValidateSensing(*this);
  Nested("render", [&] { render.Validate(); });
  for (std::size_t i = 0; i < render.snapshots_s.size(); ++i) {
    if (render.snapshots_s[i] > duration_s) {
      const std::string field = "render.snapshots[" + std::to_string(i) + "]";
      throw ValidationError(field, field + ": " + detail::FormatValue(render.snapshots_s[i]) +
                                       " is after the end of the run (duration_s " +
                                       detail::FormatValue(duration_s) + ")");
    }
  }
  const double physics_hz = 1.0 / physics.step_s;
  if (output.sample_hz > physics_hz * (1.0 + 1e-12)) {
    throw ValidationError("output.sample_hz",
                          "output.sample_hz: " + detail::FormatValue(output.sample_hz) +
                              " is out of range (0, " + detail::FormatValue(physics_hz) +
                              "] (at most the physics rate 1/physics.step_s)");
  }
}

}  // namespace totalsim::scenarios
