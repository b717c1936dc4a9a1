# A figure eight through the beacon triangle, cycled until the end of the run, steering on
# the true pose; noisy encoders make the odometry (and, as the file has no sensor: section, the
# estimate) drift away from the truth.
name: figure_eight
seed: 7
duration_s: 60
physics: {step_s: 0.001}
arena:
  size_m: [5.0, 4.0]
beacons:
  - {id: 1, position: [-2.2, 1.8]}
  - {id: 2, position: [2.2, 1.8]}
  - {id: 3, position: [0.0, -1.8], radius_m: 0.03, height_m: 0.8}
robot:
  start: {x: 0.0, y: 0.0, theta_deg: 45}
  encoder_ticks_per_rev: 1024
  encoder_tick_noise_std: 0.5
controller:
  waypoints: [[1.0, 1.0], [1.8, 0.0], [1.0, -1.0], [0.0, 0.0], [-1.0, 1.0], [-1.8, 0.0],
              [-1.0, -1.0], [0.0, 0.0]]
  speed_m_s: 0.4
  waypoint_tolerance_m: 0.1
  loop: true
  feedback: truth
expect:
  final_waypoint_error_m: 2.0
