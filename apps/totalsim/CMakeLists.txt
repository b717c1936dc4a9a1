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
