# A robot that starts outside the beacon triangle and drives between static obstacles
# (two cylinders and a rotated box) in a 6 m x 4 m arena.
name: obstacle_course
seed: 3
duration_s: 45
physics: {step_s: 0.001, solver_iterations: 10}
arena:
  size_m: [6.0, 4.0]
  wall_height_m: 0.3
  obstacles:
    - {type: cylinder, position: [-1.0, 0.9], radius_m: 0.15, height_m: 0.5}
    - {type: cylinder, position: [1.2, -0.9], radius_m: 0.1, height_m: 0.5}
    - {type: box, position: [0.0, 0.0], size_m: [0.2, 0.6], height_m: 0.5, yaw_deg: 30}
beacons:
  - {id: 1, position: [-2.8, -1.8]}
  - {id: 2, position: [2.8, -1.8]}
  - {id: 3, position: [0.0, 1.8]}
  - {id: 4, position: [2.8, 1.8]}
robot:
  start: {x: -2.5, y: -1.5, theta_deg: 0}
controller:
  waypoints: [[-1.0, -1.2], [0.0, -0.9], [1.0, 0.0], [2.3, 1.2], [1.5, 1.5], [-2.0, 1.2]]
  speed_m_s: 0.35
  feedback: odometry
expect:
  final_waypoint_error_m: 0.5
