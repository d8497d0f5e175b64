# Thesis §4.6: ASIMO crosses a gauntlet of spinning blades, flat bars on the floor
# like its other obstacles: it may step over them but never on them, and a foot must
# not be where a blade will sweep while it stands. The corridor is 1.44 m wide and
# the blades 1.4 m long, so there is no way round them. Each run keeps 2 to 4 of the
# blades, with random speeds, directions and phases; the planner knows their
# velocities (compare with --velocities false, which shows it where they are now,
# standing still). With --perception overhead-camera it learns them from a camera
# 6 m up over the middle of the corridor.
name: gauntlet
robot: asimo
map: {min: [0, 0.78], max: [8.4, 2.22], resolution: 0.01}
start: [0.4, 1.5, 0]
goals: [[8.0, 1.5]]
goal_tolerance: 0.2
duration: 120
obstacles:   # blades spinning about their centres, 2 cm high
  - {name: blade1, box: [1.4, 0.06], height: 0.02, pose: [1.6, 1.5, 0], spin: 30}
  - {name: blade2, box: [1.4, 0.06], height: 0.02, pose: [3.4, 1.5, 90], spin: -40}
  - {name: blade3, box: [1.4, 0.06], height: 0.02, pose: [5.2, 1.5, 45], spin: 35}
  - {name: blade4, box: [1.4, 0.06], height: 0.02, pose: [7.0, 1.5, 0], spin: -25}
randomise: {seed: 11, spin: [20, 45], reverse: true, phase: true, keep: [2, 4]}
runs: 40
stop_on_collision: true
velocities_known: true
# The robot stands at the start while it plans the whole crossing (2 s); then 0.5 s a step.
# A 2 cm lattice: at 1 cm the first plan through blades seen 13.6 cm wide did not reach
# the goal in 2 s (104,000 expansions), and the walk followed partial plans into the
# blades' circles; nothing in a corridor needs centimetre footholds.
# Where a step's 0.5 s finds no way on and no blade can reach the feet, the robot stands
# and thinks for 2 s (think_budget): through the camera's wider blades a run's 2 s first
# plan fell short of the goal, and 0.5 s plans then dithered at blade 1 for 120 s.
# Through the camera, plans keep 3 mm further from the blades for each second ahead
# they are predicted, up to 12 mm (moving_spread), and are kept while they clear the
# blades as estimated: plans to the goal made with 5 mm to spare broke within 2-5
# steps, as the next estimates of the blades' turn rates moved their tips by more.
planner: {budget: 0.5, first_budget: 2, think_budget: 2, anytime: true, weight: 2.5, heuristic: dijkstra, time_resolution: 0.2, lattice: 0.02,
          moving_spread: [0.003, 0.012]}
# Blades 6 pixels wide: no opening. Seen blades are already twice as wide as they are
# (pixel hull and outline margin), so plans keep only 5 mm more from them.
perception: {type: none, size: [1024, 768], camera_height: 6, morphology: [0, 1], plan_margin: 0.005}
