# Thesis §6.11: HRP-2 approaches and climbs the white stairs (3 steps, 15 cm rise,
# 30 cm run) from 15 starts at different distances and headings. The terrain is the
# stairs' height map from a top-down render of the scene. A run succeeds when both
# feet stand on the top tread; every foothold must lie fully on one tread or the
# floor (the planner's flatness limits).
name: hrp2-stairs
robot: hrp2
map: {min: [-3.2, -2.0], max: [1.4, 2.0], resolution: 0.01}
terrain: {scene: ../stairs_white.json, ignore: [floor]}
starts:
  - [-1.0, 0.0, 0]
  - [-1.5, 0.0, 0]
  - [-2.0, 0.0, 0]
  - [-2.5, 0.0, 0]
  - [-1.2, 0.6, -30]
  - [-1.8, -0.8, 30]
  - [-2.4, 1.2, -45]
  - [-1.5, -1.5, 60]
  - [-2.8, 0.0, 0]
  - [-1.0, 1.3, -90]
  - [-1.0, -1.3, 90]
  - [-2.0, 1.6, 0]
  - [-2.6, -1.4, 20]
  - [-1.4, 0.3, 180]
  - [-2.2, -0.4, -120]
goals: [[0.75, 0.0]]
goal_tolerance: 0.06
goal_both_feet: true
success: {top_tread: 0.45}
duration: 60
planner: {budget: 0.5, first_budget: 10, anytime: true, weight: 2.5, heuristic: dijkstra}
# With --perception range-sensor: a time-of-flight sensor on the head (176 x 144,
# 44 degrees across, as a SwissRanger SR4000), pitched 50 degrees down so that it sees
# the floor from 0.6 m to 2.2 m ahead; the planner walks on the height map it builds,
# with footholds 2 cm clear of any step's edge (the map puts edges a cell or two
# towards the sensor: a cell keeps its highest return).
perception: {type: none, size: [176, 144], fps: 10, field_of_view: 44, pitch: 50, depth_noise: 0.005, ground_margin: 0.02}
