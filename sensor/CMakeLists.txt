# The rotating beacon sensor on top of sim/: a turret spinning at a fixed rate, a light beam
# ray-cast through the world, an angular encoder latched at each beacon edge. Its output is
# localization::BeaconDetection; no Bullet type reaches this folder.
totalsim_component(totalsim_sensor
  SOURCES sensor_params.cpp beacon_sensor.cpp
  DEPS totalsim_sim totalsim_core Eigen3::Eigen)
