# Thesis ch. 5: HRP-2 walks between goals in a room whose obstacles move: two boxes
# slide across it, a cart turns slowly, and an experimenter keeps pushing the markers
# into the path. The goal moves on when the robot is about to reach it.
name: hrp2-room
robot: hrp2
map: {min: [0, 0], max: [5, 4], resolution: 0.01}
start: [0.6, 2.0, 0]
goals: [[4.4, 2.0], [0.8, 0.8], [4.2, 3.2]]
goal_tolerance: 0.2
goal_moves: true
duration: 300
obstacles:
  - {name: marker1, box: [0.40, 0.25], height: 0.01, pose: [1.6, 2.1, 20]}
  - {name: marker2, box: [0.30, 0.30], height: 0.01, pose: [2.6, 1.4, 0]}
  - {name: marker3, box: [0.50, 0.12], height: 0.01, pose: [3.2, 2.6, -35]}
  - {name: crate, box: [0.40, 0.30], height: 0.45, pose: [1.0, 0.3, 0], velocity: [0.01, 0.012]}
  - {name: box, box: [0.30, 0.30], height: 0.35, pose: [4.5, 3.6, 0], velocity: [-0.012, -0.01]}
  - {name: cart, box: [0.60, 0.35], height: 0.8, pose: [2.6, 3.0, 0], spin: 6}
experimenter: {every: 8, ahead: [3, 7], seed: 5, clearance: 0.5}
planner: {budget: 0.5, anytime: true, weight: 2.5, heuristic: dijkstra}
