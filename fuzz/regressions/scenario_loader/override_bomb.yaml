beacons:
  - {id: 1, position: [0.0, 1.0]}
  - {id: 2, position: [-0.866, -0.5]}
  - {id: 3, position: [0.866, -0.5]}
controller:
  waypoints: [[1.0, -1.0]]
#%set
robot={x0: &x0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1], x1: &x1 [*x0, *x0, *x0, *x0, *x0, *x0, *x0, *x0, *x0, *x0], x2: &x2 [*x1, *x1, *x1, *x1, *x1, *x1, *x1, *x1, *x1, *x1], x3: &x3 [*x2, *x2, *x2, *x2, *x2, *x2, *x2, *x2, *x2, *x2], x4: &x4 [*x3, *x3, *x3, *x3, *x3, *x3, *x3, *x3, *x3, *x3], x5: &x5 [*x4, *x4, *x4, *x4, *x4, *x4, *x4, *x4, *x4, *x4], x6: &x6 [*x5, *x5, *x5, *x5, *x5, *x5, *x5, *x5, *x5, *x5]}
