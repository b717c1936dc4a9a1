# Pure math on Eigen: no Bullet, no OSMesa. Usable on a real robot.
file(GLOB _localization_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
totalsim_component(totalsim_localization
  SOURCES ${_localization_sources}
  DEPS totalsim_core Eigen3::Eigen)
