# Real-time factor of whole scenario runs (physics + robot + metrics, no rendering).
add_executable(bench_scenarios runner_bench.cpp)
target_link_libraries(bench_scenarios PRIVATE totalsim_scenarios benchmark::benchmark totalsim_warnings)
target_compile_definitions(bench_scenarios PRIVATE TOTALSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
