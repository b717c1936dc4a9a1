# Bullet dynamics world, static scene and robot bodies. Bullet stays private: the public
# headers speak Eigen, so nothing above sim/ sees a Bullet type or include path.
totalsim_component(totalsim_sim
  SOURCES world_config.cpp world.cpp diff_drive_body.cpp static_scene.cpp
  DEPS totalsim_core Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::BULLET)
