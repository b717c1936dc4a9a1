# Scenario files, their loader, the run loop and the run-directory writers: the component
# that wires sim/, robot/ (and later sensor/, localization/) together.
file(GLOB _scenarios_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
totalsim_component(totalsim_scenarios
  SOURCES ${_scenarios_sources}
  DEPS totalsim_core totalsim_sim totalsim_robot totalsim_sensor totalsim_localization nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp NLopt::nlopt)
# Under the sanitizers the whole tree compiles at -O1 (CMakePresets.json, asan).
