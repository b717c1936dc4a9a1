# A 1280x960 snapshot (render + PNG) against libpng alone at its default settings on the same
# image (the anchor, same run; goal: ratio <= 1), and the first snapshot of a run (goal <= 3x).
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE totalsim_render PNG::PNG benchmark::benchmark
                                           totalsim_warnings)

# Writes docs/images/example_top.png and example_perspective.png (the README pictures):
#   build/release/bench/render/render_examples [OUT_DIR]
add_executable(render_examples render_examples.cpp)
target_link_libraries(render_examples PRIVATE totalsim_render totalsim_warnings)
target_compile_definitions(render_examples PRIVATE TOTALSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
