# Pure math on Eigen: no Bullet, no OSMesa. Usable on a real robot.
totalsim_component(totalsim_localization
  SOURCES total.cpp total_batch.cpp baselines.cpp error_map.cpp pose_ekf.cpp beacon_localizer.cpp
          layout_quality.cpp
  DEPS totalsim_core Eigen3::Eigen)
