# The scenario format: the field lists (schema), YAML reading and writing, overrides, the file
# limits, the loader, feasibility, the fingerprint; and the shipped scenario files.
file(GLOB _scenarios_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
totalsim_component(totalsim_scenarios
  SOURCES ${_scenarios_sources}
  DEPS totalsim_core totalsim_sim totalsim_robot totalsim_sensor totalsim_localization
  PRIVATE_DEPS yaml-cpp)
# Under the sanitizers, -O0 as the command-line code: YAML reading, field lists and checks,
# a few milliseconds a run (41 s to compile at -O1 with ASan + UBSan).
if(TOTALSIM_SANITIZE)
  target_compile_options(totalsim_scenarios PRIVATE -O0)
endif()
