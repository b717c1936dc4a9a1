# Pure math on Eigen: no Bullet, no OSMesa. Usable on a real robot.
file(GLOB _localization_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
totalsim_component(totalsim_localization
  SOURCES ${_localization_sources}
  DEPS totalsim_core Eigen3::Eigen)
# The error map's per-trial loops (position error, the B1 heading through an inline atan2)
# vectorize only when sqrt needs no errno and a guarded division may be computed on both sides
# of a select. Neither flag changes a result (NaN and infinities keep their meaning): the maps
# stay bit-identical, about 3x faster in that loop.
set_source_files_properties(error_map.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")
# Under the sanitizers the tree compiles at -O1 (CMakePresets.json, asan), but the three files
# with an x86-64-v3 (FMA) clone stay at -O2: GCC fuses a*b+c into FMA only from -O2, and the
# asan tree must give the release tree's trajectories bit for bit
# (asan.builds.identical_trajectories). Without FMA, -O1 and -O2 give the same IEEE results.
if(TOTALSIM_SANITIZE)
  set_property(SOURCE total.cpp total_batch.cpp error_map.cpp APPEND PROPERTY COMPILE_OPTIONS -O2)
endif()
# ToTal's kernels (target clones with FMA) are compiled each on its own, never in a unity batch:
# their code, and so every trajectory, must not depend on what else a batch holds.
set_source_files_properties(total.cpp total_batch.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
