# Real-time factor of whole scenario runs (physics + robot + metrics, no rendering).
add_executable(bench_scenarios runner_bench.cpp)
target_link_libraries(bench_scenarios PRIVATE totalsim_run benchmark::benchmark totalsim_warnings)
target_compile_definitions(bench_scenarios PRIVATE TOTALSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Soak: the default closed loop looping for 3600 simulated seconds, per-minute RTF, memory and
# errors (a plain program, not a Google Benchmark: it runs once).
add_executable(soak soak.cpp)
target_link_libraries(soak PRIVATE totalsim_run totalsim_warnings)
target_compile_definitions(soak PRIVATE TOTALSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# `totalsim place` on the 4 m arena with a pillar (bench/scenarios/place_pillar.yaml).
add_executable(bench_place place_bench.cpp)
target_link_libraries(bench_place PRIVATE totalsim_studies benchmark::benchmark totalsim_warnings)
target_compile_definitions(bench_place PRIVATE TOTALSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Replay against simulation in one process, and the log parser against a plain C reading.
add_executable(bench_replay replay_bench.cpp)
target_link_libraries(bench_replay PRIVATE totalsim_run benchmark::benchmark totalsim_warnings)
target_compile_definitions(bench_replay PRIVATE TOTALSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
