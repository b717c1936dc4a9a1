# Every dependency comes from a Debian 12 package (scripts/setup.sh installs them).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Debian's BulletConfig.cmake is broken (relative include dir): use pkg-config.
# Single precision: fast enough for the 100x real-time goal, and 0.5 um resolution in a 4 m arena.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
# The renderer's back ends: OSMesa and EGL, each built when its library is found (at least one).
# No libGL: GL calls go through each context's own entry points (render/detail/gl.hpp).
option(TOTALSIM_WITH_OSMESA "Build the OSMesa back end when libosmesa6-dev is installed" ON)
option(TOTALSIM_WITH_EGL "Build the EGL back end when libegl-dev is installed" ON)
set(TOTALSIM_HAVE_OSMESA OFF)
set(TOTALSIM_HAVE_EGL OFF)
if(TOTALSIM_WITH_OSMESA)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  set(TOTALSIM_HAVE_OSMESA ${OSMESA_FOUND})
endif()
if(TOTALSIM_WITH_EGL)
  pkg_check_modules(EGL IMPORTED_TARGET egl)
  set(TOTALSIM_HAVE_EGL ${EGL_FOUND})
endif()
if(NOT TOTALSIM_HAVE_OSMESA AND NOT TOTALSIM_HAVE_EGL)
  message(FATAL_ERROR "The renderer needs OSMesa or EGL: install the Debian packages "
                      "libosmesa6-dev, or libegl-dev libegl-mesa0 libgbm-dev")
endif()
message(STATUS "Render back ends: OSMesa ${TOTALSIM_HAVE_OSMESA}, EGL ${TOTALSIM_HAVE_EGL}")
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(NLopt REQUIRED)  # libnlopt-dev: the optimizer of `totalsim place`
if(TOTALSIM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(TOTALSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
