# Scenario files, their loader, the run loop and the run-directory writers: the component
# that wires sim/, robot/ (and later sensor/, localization/) together.
file(GLOB _scenarios_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
totalsim_component(totalsim_scenarios
  SOURCES ${_scenarios_sources}
  DEPS totalsim_core totalsim_sim totalsim_robot totalsim_sensor totalsim_localization nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp NLopt::nlopt)
# Under the sanitizers the input/output code compiles at -O1 (see apps/totalsim/CMakeLists.txt):
# parsing YAML, writing run files and tabulating sweeps compute no trajectory.
if(TOTALSIM_SANITIZE)
  # By name: the loader and schema (scenario_loader*, schema*, yaml_*, overrides*), the run
  # files (run_output*) and the sweeps (sweep*).
  foreach(_source ${_scenarios_sources})
    get_filename_component(_name ${_source} NAME)
    if(_name MATCHES "^(scenario_loader|schema|yaml_|overrides|run_output|sweep)")
      set_source_files_properties(${_source} PROPERTIES COMPILE_OPTIONS -O1)
    endif()
  endforeach()
endif()
