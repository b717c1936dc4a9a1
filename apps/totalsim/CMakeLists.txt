# The per-row work of `totalsim triangulate` (line splitting, parsing, triangulation, output
# rows), a library of its own so that tests and the fuzz target run the very code the CLI runs.
add_library(totalsim_triangulate_rows STATIC triangulate_rows.cpp)
target_include_directories(totalsim_triangulate_rows PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(totalsim_triangulate_rows PUBLIC totalsim_localization
                                                PRIVATE totalsim_warnings)

add_executable(totalsim main.cpp triangulate_command.cpp run_command.cpp errormap_command.cpp
                        render_command.cpp render_observer.cpp progress.cpp)
target_include_directories(totalsim PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(totalsim PRIVATE totalsim_triangulate_rows totalsim_localization
                                       totalsim_scenarios CLI11::CLI11 totalsim_warnings)
target_link_libraries(totalsim PRIVATE totalsim_render)
target_sources(totalsim PRIVATE sweep_command.cpp)
target_sources(totalsim PRIVATE place_command.cpp)
# Under the sanitizers the command-line code compiles at -O1, as the tests do: CLI11 and JSON
# templates at -O2 with ASan + UBSan cost 50-100 s per file, and nothing here computes a
# trajectory (the libraries that do keep -O2, so the release and asan runs stay bit-identical).
if(TOTALSIM_SANITIZE)
  target_compile_options(totalsim PRIVATE -O1)
endif()
