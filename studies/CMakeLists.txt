# Studies over many runs or points: parameter sweeps (and their merge), beacon placement, and
# the error-map driver (its cases and report files). They draw nothing: pictures/ does.
file(GLOB _studies_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
totalsim_component(totalsim_studies
  SOURCES ${_studies_sources}
  DEPS totalsim_run nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp NLopt::nlopt)
# The version the suite's reports name (junit.xml properties, results.json, report.html).
target_compile_definitions(totalsim_studies PRIVATE TOTALSIM_VERSION="${PROJECT_VERSION}")
# Under the sanitizers, -O0 as the command-line code: suites, sweeps, reports and placement's
# driver are JSON, YAML and file work (the per-point computing is in run/ and localization/,
# which keep the tree's -O1), and these files took 69 s to compile at -O1 with ASan + UBSan.
if(TOTALSIM_SANITIZE)
  target_compile_options(totalsim_studies PRIVATE -O0)
endif()
