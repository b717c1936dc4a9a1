# The default scenario, the product's closed loop: a 2 m square driven once at 0.3 m/s,
# steering on the beacon localizer's estimate (rotating sensor at 10 Hz, 3600 rays per
# revolution, EKF fusion); three beacons on a circle of radius 1.8 m around it (outside the
# path: beacons are solid cylinders). See scenarios/README.md for every key, its unit, default and range.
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
  feedback: estimate
sensor:
  rotation_hz: 10
  rays_per_rev: 3600
localization:
  fusion: ekf
expect:
  # Sensor: 0.01 deg noise, 0.1 deg ray grid and a 2^16-tick encoder give sigma_phi ~ 0.03 deg
  # (5e-4 rad); at 1-3 m from the beacons eq. (31) puts a fix within a few mm. The filter's
  # residue (rolling scan while turning) stays below 1 cm: 5 cm / 2 deg keep the issue's
  # targets with a wide margin.
  position_rmse_m: 0.05
  heading_rmse_deg: 2.0
  # The follower stops within its 5 cm tolerance of the last waypoint, judged on the estimate;
  # the estimate is ~1 cm off the truth.
  final_waypoint_error_m: 0.1
  min_fixes_accepted: 1000  # 60 s x 3 beacons x 10 rev/s = 1800 detections (all fused today)
output: {sample_hz: 100}
