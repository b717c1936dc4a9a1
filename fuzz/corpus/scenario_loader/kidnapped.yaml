# A kidnapped robot: at t = 8 s the true robot is carried 0.6 m and turned 60 deg; the odometry
# is not told. The localizer rejects the first fixes (innovation gate), builds a second
# hypothesis from them and re-initializes; the controller then steers on the right pose again.
name: kidnapped
seed: 17
duration_s: 18
arena: {size_m: [4.0, 4.0]}
beacons:
  - {id: 1, position: [0.0, 1.8]}
  - {id: 2, position: [-1.559, -0.9]}
  - {id: 3, position: [1.559, -0.9]}
robot:
  start: {x: -0.8, y: -0.8, theta_deg: 0}
controller:
  waypoints: [[0.8, -0.8], [0.8, 0.8], [-0.8, 0.8], [-0.8, -0.8]]
  speed_m_s: 0.3
  loop: true
  feedback: estimate
sensor: {rotation_hz: 10, rays_per_rev: 3600}
kidnap: {t_s: 8, x: 0.0, y: 0.0, theta_deg: 60}
expect:
  # Re-initialization needs max(reinit_after_rejections = 4, beacons + 1 = 4) consistent fixes,
  # one per detection (30 per second): ~0.15 s, then the EKF settles within a few revolutions
  # (0.1 s each). 1 s is ~3x the measured time.
  kidnap_recovery_s: 1.0
  final_position_error_m: 0.02
