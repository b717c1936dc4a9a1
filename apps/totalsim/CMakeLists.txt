add_executable(totalsim main.cpp triangulate_command.cpp run_command.cpp errormap_command.cpp
                        render_command.cpp render_observer.cpp)
target_include_directories(totalsim PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(totalsim PRIVATE totalsim_localization totalsim_scenarios CLI11::CLI11
                                       totalsim_warnings)
target_link_libraries(totalsim PRIVATE totalsim_render)
target_sources(totalsim PRIVATE sweep_command.cpp)
