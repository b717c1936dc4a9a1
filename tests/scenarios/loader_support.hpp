#pragma once
/// Helpers shared by the scenario tests.

#include <string>
#include <vector>

#include "scenarios/scenario_loader.hpp"

namespace totalsim::scenarios::testing {

/// The message of the ScenarioError that loading yaml (with overrides) throws; "" if none.
inline std::string LoadError(const std::string& yaml, const std::vector<Override>& overrides = {}) {
  try {
    LoadScenarioString(yaml, "x.yaml", overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace totalsim::scenarios::testing
