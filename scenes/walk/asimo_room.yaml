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
  - {name: m3, box: [0.50, 0.12], height: 0.01, pose: [3.2, 2.6, -35]}
  - {name: m4, box: [0.25, 0.45], height: 0.01, pose: [2.2, 3.1, 10]}
  - {name: m5, box: [0.35, 0.20], height: 0.01, pose: [3.8, 1.1, 60]}
  - {name: m6, box: [0.20, 0.20], height: 0.01, pose: [1.2, 1.0, 45]}
  - {name: m7, polygon: [[0, 0], [0.45, 0], [0, 0.35]], height: 0.01, pose: [2.9, 0.5, 0]}
  - {name: m8, box: [0.60, 0.10], height: 0.01, pose: [1.5, 3.4, 0]}
experimenter: {every: 6, ahead: [3, 7], seed: 3, clearance: 0.45}
planner: {budget: 0.5, anytime: true, weight: 2.5, heuristic: dijkstra}
# With --perception overhead-camera: a 640 x 480 camera 4 m up over the middle of the
# room (8 mm pixels at the floor). No opening: it cuts the acute tips of the
# triangular marker, and noise specks fall under the blob finder's minimum area anyway.
perception: {type: none, size: [640, 480], camera_height: 4, morphology: [0, 1]}
