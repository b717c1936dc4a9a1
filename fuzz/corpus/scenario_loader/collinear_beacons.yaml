# Three collinear beacons (on y = 1.5): ToTal needs no special case (the paper's claim); the
# robot drives parallel to the beacon line, 2 m away, never on it.
name: collinear_beacons
seed: 13
duration_s: 10
arena: {size_m: [4.0, 4.0]}
beacons:
  - {id: 1, position: [-1.5, 1.5]}
  - {id: 2, position: [0.0, 1.5]}
  - {id: 3, position: [1.5, 1.5]}
robot:
  start: {x: -1.2, y: -0.5, theta_deg: 0}
controller:
  waypoints: [[1.2, -0.5]]
  speed_m_s: 0.3
  feedback: estimate
sensor: {rotation_hz: 10, rays_per_rev: 3600}
expect:
  # Collinear beacons are a weak geometry along the beacon line's normal (the angles between
  # beacons change slowly with the distance): ~1 cm per fix at sigma_phi ~ 0.03 deg, 2 m away;
  # thresholds 3x the measured figures.
  position_rmse_m: 0.03
  heading_rmse_deg: 1.5
  final_waypoint_error_m: 0.08
