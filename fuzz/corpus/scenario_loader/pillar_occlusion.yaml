# A pillar between the path and beacon 1 hides it for ~1.5 s: with three beacons no triplet can
# be formed, the estimate coasts on odometry, then recovers when the beacon reappears.
name: pillar_occlusion
seed: 11
duration_s: 10
arena:
  size_m: [4.0, 4.0]
  obstacles:
    # Shadow of a 0.15 m pillar at 1 m from the path, beacon 2.8 m away: x in about [-0.23, 0.23].
    - {type: cylinder, position: [0.0, 0.0], radius_m: 0.15, height_m: 0.5}
beacons:
  - {id: 1, position: [0.0, 1.8]}
  - {id: 2, position: [-1.559, -0.9]}
  - {id: 3, position: [1.559, -0.9]}
robot:
  start: {x: -1.0, y: -1.0, theta_deg: 0}
controller:
  waypoints: [[1.2, -1.0]]
  speed_m_s: 0.3
  feedback: estimate
sensor: {rotation_hz: 10, rays_per_rev: 3600}
expect:
  # Coasting 1.5 s on 2048-tick odometry (~1e-4 m^2/m) drifts < 1 cm; after the beacon is seen
  # again the estimate is back to the fix accuracy (a few mm): 2 cm at the end.
  final_position_error_m: 0.02
  position_rmse_m: 0.03
  final_waypoint_error_m: 0.08
