beacons:
  - {id: 1, position: [0.0, 1.0]}
  - {id: 2, position: [-0.866, -0.5]}
  - {id: 3, position: [0.866, -0.5]}
controller:
  waypoints: [[1.0, -1.0]]
#%set
physics.step_s=1e-300
duration_s=.inf
sensor.rays_per_rev=1e12
render.every_s=1e-9
