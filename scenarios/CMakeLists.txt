# Scenario files, their loader, the run loop and the run-directory writers: the component
# that wires sim/, robot/ (and later sensor/, localization/) together.
totalsim_component(totalsim_scenarios
  SOURCES scenario.cpp scenario_loader.cpp feasibility.cpp run_output.cpp runner.cpp closed_loop.cpp sweep.cpp
          physics_watchdog.cpp localization_health.cpp placement.cpp
  DEPS totalsim_core totalsim_sim totalsim_robot totalsim_sensor totalsim_localization nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp NLopt::nlopt)
# Under the sanitizers the input/output code compiles at -O1 (see apps/totalsim/CMakeLists.txt):
# parsing YAML, writing run files and tabulating sweeps compute no trajectory.
if(TOTALSIM_SANITIZE)
  set_source_files_properties(scenario_loader.cpp run_output.cpp sweep.cpp PROPERTIES COMPILE_OPTIONS -O1)
endif()
