# A path outside the beacon triangle (the paper's triangle, unit circle), 1.2 to 2 m from its
# centre: the geometry is weaker (1/|D| larger), the fixes noisier, but ToTal still works.
name: outside_triangle
seed: 5
duration_s: 12
arena: {size_m: [5.0, 5.0]}
beacons:
  - {id: 1, position: [0.0, 1.0]}
  - {id: 2, position: [-0.866, -0.5]}
  - {id: 3, position: [0.866, -0.5]}
robot:
  start: {x: 1.6, y: -1.2, theta_deg: 90}
controller:
  waypoints: [[1.6, 1.2]]
  speed_m_s: 0.3
  feedback: estimate
sensor: {rotation_hz: 10, rays_per_rev: 3600}
expect:
  # Outside the triangle the error factor of eq. (31) is several times larger than inside (the
  # robot crosses the critic-circle side of beacons 1 and 3): ~1 cm per fix with sigma_phi ~
  # 0.03 deg at 2-3 m; thresholds 3x the measured figures.
  position_rmse_m: 0.03
  heading_rmse_deg: 1.5
  final_waypoint_error_m: 0.08
