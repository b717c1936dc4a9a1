# The default scenario: a 2 m square driven once on odometry feedback, three beacons on a
# circle of radius 1.8 m around it (outside the path: beacons are solid cylinders). See scenarios/README.md for every key, its unit, default and range.
name: square_loop
seed: 1
duration_s: 60
physics: {step_s: 0.001}
arena:
  size_m: [4.0, 4.0]
beacons:
  - {id: 1, position: [0.0, 1.8]}
  - {id: 2, position: [-1.559, -0.9]}
  - {id: 3, position: [1.559, -0.9]}
robot:
  start: {x: 0.0, y: -1.0, theta_deg: 0}
  wheel_radius_m: 0.05
  wheel_base_m: 0.30
  mass_kg: 4.0
  max_wheel_speed_rad_s: 20
  encoder_ticks_per_rev: 2048
controller:
  waypoints: [[1.0, -1.0], [1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0]]
  speed_m_s: 0.3
  loop: false
  feedback: odometry
expect:
  position_rmse_m: 0.05
  heading_rmse_deg: 2.0
  final_waypoint_error_m: 0.1
output: {sample_hz: 100}
