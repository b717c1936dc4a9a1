# Every dependency comes from a Debian 12 package (scripts/setup.sh installs them).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Debian's BulletConfig.cmake is broken (relative include dir): use pkg-config.
# Single precision: fast enough for the 100x real-time goal, and 0.5 um resolution in a 4 m arena.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
# OSMesa alone: linking libGL as well routes GL calls to glvnd and renders nothing.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(TOTALSIM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(TOTALSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
