# The placement benchmark (bench_place): a 4 m x 4 m arena with one pillar, three beacons on
# the walls, the default sensor, a 0.05 m workspace grid. `totalsim place` moves the beacons
# along the walls' inner faces to minimize the 95th percentile of the predicted position std.
name: place_pillar
seed: 1
duration_s: 20
arena:
  size_m: [4.0, 4.0]
  obstacles:
    - {type: cylinder, position: [0.6, 0.4], radius_m: 0.15, height_m: 0.5}
beacons:
  - {id: 1, position: [1.98, 1.98]}
  - {id: 2, position: [1.98, 1.0]}
  - {id: 3, position: [1.0, 1.98]}
robot:
  start: {x: -1.0, y: -1.0, theta_deg: 0}
controller:
  waypoints: [[1.2, -1.0], [1.2, 1.2], [-1.0, 1.2], [-1.0, -1.0]]
  speed_m_s: 0.4
  loop: true
  feedback: truth
sensor: {rotation_hz: 10}
place:
  grid_step_m: 0.05
  min_separation_m: 0.5
