#pragma once
/// Reads a scenario YAML file into the plain structs of scenario.hpp and validates it.
///
/// The file is strict: unknown keys, duplicate keys, wrong types and missing required keys
/// (beacons, controller.waypoints) are errors, and every error names the file, the line, the
/// key path, the value and, for ranges, the allowed interval, e.g.
/// `scenarios/x.yaml:12: robot.wheel_radius_m: -0.05 is out of range (0, 1]`.
/// Command-line overrides (`--set key.path=value`) are applied to the YAML tree before the
/// structs are filled, so they go through exactly the same checks.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scenarios/scenario.hpp"

namespace totalsim::scenarios {

/// A scenario that could not be loaded. what() is the complete one-line message, starting
/// with "FILE:LINE: " (or "FILE (--set k=v): " when an override is at fault).
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string key_path, const std::string& message)
      : std::runtime_error(message), key_path_(std::move(key_path)) {}
  /// The YAML key path at fault, e.g. "arena.obstacles[1].radius_m"; empty for file-level errors.
  const std::string& key_path() const { return key_path_; }

 private:
  std::string key_path_;
};

/// One `--set key.path=value` override. The value is YAML text (a number, a string, a list
/// such as `[[0,0],[1,1]]` or a map); the path uses `.` between keys and `[i]` for list items.
struct Override {
  std::string path;
  std::string value;
};

/// Splits "key.path=value" at the first '='. Throws ScenarioError when there is no '=' or the
/// path is empty.
Override ParseOverride(std::string_view assignment);

/// Loads, overrides and validates the scenario file at path. Throws ScenarioError on any
/// problem (missing or unreadable file, YAML syntax, schema, range, cross-field rules).
Scenario LoadScenarioFile(const std::filesystem::path& path,
                          const std::vector<Override>& overrides = {});

/// The scenario file at path with the overrides applied, as YAML text that loads back into the
/// same Scenario (comments and formatting are not kept). Throws ScenarioError like
/// LoadScenarioFile, whose checks it runs.
std::string EffectiveScenarioYaml(const std::filesystem::path& path,
                                  const std::vector<Override>& overrides = {});

/// As LoadScenarioFile, from YAML text; source_name stands for the file name in messages.
Scenario LoadScenarioString(std::string_view yaml, const std::string& source_name,
                            const std::vector<Override>& overrides = {});

}  // namespace totalsim::scenarios
