#pragma once
/// `--set key.path=value` overrides written into a scenario's YAML tree before it is read
/// (internal to scenarios/; ParseOverride is public, in scenario_loader.hpp). An override goes
/// through the same schema checks as the file: it may name any path, and the field lists of
/// schema.hpp decide whether the key exists.

#include <yaml-cpp/yaml.h>

#include "scenarios/scenario_loader.hpp"
#include "scenarios/yaml_reader.hpp"

namespace totalsim::scenarios::overrides {

/// Writes one override into the tree, creating maps on the way; list items must exist. Throws
/// ScenarioError located at the override ("FILE (--set k=v): ...").
void ApplyOverride(const yaml_reader::Context& ctx, YAML::Node& root, const Override& o);

}  // namespace totalsim::scenarios::overrides
