# Tests that run the totalsim binary itself on files (TOTALSIM_CLI_PATH).
totalsim_tests_in_directory(DEPS totalsim_localization nlohmann_json::nlohmann_json LABELS cli)
file(GLOB _cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${_cli_tests})
  get_filename_component(_stem ${source} NAME_WE)
  add_dependencies(apps_${_stem} totalsim)
endforeach()
# The per-row work of `totalsim triangulate`, tested as a library (the fuzz target's too).
if(TARGET apps_triangulate_rows_test)
  target_link_libraries(apps_triangulate_rows_test PRIVATE totalsim_triangulate_rows)
endif()
