# The closed loop of the product, short: a 1.6 m square at 0.3 m/s steering on the estimate
# (sensor at 10 Hz, 3600 rays). The robot must really reach its waypoints (true pose) and the
# estimate must track the truth.
name: square_closed_loop
seed: 3
duration_s: 30  # 6.4 m at 0.3 m/s, four turns on the spot and the final approach
arena: {size_m: [4.0, 4.0]}
beacons:
  - {id: 1, position: [0.0, 1.8]}
  - {id: 2, position: [-1.559, -0.9]}
  - {id: 3, position: [1.559, -0.9]}
robot:
  start: {x: -0.8, y: -0.8, theta_deg: 0}
  encoder_ticks_per_rev: 2048
controller:
  waypoints: [[0.8, -0.8], [0.8, 0.8], [-0.8, 0.8], [-0.8, -0.8]]
  speed_m_s: 0.3
  feedback: estimate
sensor: {rotation_hz: 10, rays_per_rev: 3600}
expect:
  # Default sensor: 0.01 deg noise, 0.1 deg ray grid, 2^16-tick encoder: sigma_phi ~ 0.03 deg
  # (5e-4 rad); at 1-3 m from the beacons eq. (31) gives a few mm per fix. The filter adds the
  # rolling-scan residue while turning: 2 cm RMSE and 1 deg are ~5x the measured figures.
  position_rmse_m: 0.02
  heading_rmse_deg: 1.0
  fix_position_rmse_m: 0.02
  # The follower stops within its 5 cm waypoint tolerance of the true last waypoint when the
  # estimate is within ~1 cm of the truth.
  final_waypoint_error_m: 0.07
