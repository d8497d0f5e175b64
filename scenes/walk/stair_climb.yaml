# Thesis §8.4.2: HRP-2 approaches and climbs the white stairs, keeping them in view
# for as long as it can. It starts beside them, facing them: the direct way round to
# their front turns them out of view. Side walls, as stairs often have, keep it from
# climbing the first tread from the side. Steps landing on the treads cost nothing: once it climbs,
# the stairs leave the view whatever it does. The head centres the top tread, where
# the robot will stand.
name: stair-climb
robot: hrp2
map: {min: [-3.2, -2.0], max: [1.4, 2.4], resolution: 0.01}
terrain: {scene: ../stairs_walled.json, ignore: [floor]}
start: [0.9, 1.5, -135]
goals: [[0.75, 0.0]]
goal_tolerance: 0.06
goal_both_feet: true
success: {top_tread: 0.45}
duration: 60
planner: {budget: 0.5, first_budget: 0.5, anytime: true, weight: 6, heuristic: dijkstra, torso_guide: {cell: 0.1, headings: 24}}
view: {target: stairs, aim: [0.75, 0.0, 0.45], low_cost_on_target: true, aware: [visibility], unaware: []}
