# Driving fast (1 m/s along a 2.4 m line and back) on truth feedback, so that runs with and
# without rolling-scan compensation follow the same path: at 1 m/s the robot moves 10 cm during
# one 0.1 s revolution (a triplet spans about 2/3 of one), which the compensation removes.
name: fast_drive
seed: 19
duration_s: 8
arena: {size_m: [4.0, 4.0]}
beacons:
  - {id: 1, position: [0.0, 1.8]}
  - {id: 2, position: [-1.559, -0.9]}
  - {id: 3, position: [1.559, -0.9]}
robot:
  start: {x: -1.2, y: -0.6, theta_deg: 0}
  max_wheel_speed_rad_s: 40
controller:
  waypoints: [[1.2, -0.6], [1.2, 0.4], [-1.2, 0.4]]
  speed_m_s: 1.0
  feedback: truth
sensor: {rotation_hz: 10, rays_per_rev: 3600}
localization: {rolling_scan_compensation: true}
expect:
  # With compensation the triplet is brought to one time; what is left is the bearing noise
  # (a few mm) and the odometry between the bearings: 1.5 cm RMSE, ~3x the measured figure.
  # Without it (--set localization.rolling_scan_compensation=false) the fixes carry up to ~7 cm
  # of motion blur (and most fail the innovation gate): the test compares both.
  fix_position_rmse_m: 0.015
