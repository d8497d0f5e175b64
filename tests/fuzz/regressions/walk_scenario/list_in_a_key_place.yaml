# Thesis §4.5: ASIMO walks a room of flat markers on the floor for 10 minutes while an
# experimenter keeps pushing markers into its path and the goal moves away whenever
# it is about to be reached.
name: asimo-room
robot: asimo
map: {min: [0, 0], max: [5, 4], resolution: 0.01}
start: [0.6, 2.0, 0]
goals: [[4.4, 2.0], [0.8, 0.7], [4.2, 3.3], [0.8, 3.3]]
goal_tolerance: 0.2
goal_moves: true
duration: 600
obstacles:   # cardboard markers: keep-out, 1 cm high (stepped over, never on)
  - {name: m1, box: [0.40, 0.25], height: 0.01, pose: [1.6, 2.1, 20]}
  - {name: m2, box: [0.30, 0.30], height: 0.01, pose: [2.6, 1.4, 0]}
  - {name: m3, box: [0.50, 0.12], height: 0.01,  [0, 1]}
