# Thesis §8.8.1: the stair climb of stair_climb.yaml with the closed loop replanning
# at every step from the feet the tracker localises (§8.7), against the same plan
# walked as first made. Each landing slips by a centimetre or so; the replanning
# robot sees where it truly stands until it climbs, and corrects its steps.
name: stair-climb-replanning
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
view: {target: stairs, aim: [0.75, 0.0, 0.45], low_cost_on_target: true, aware: [visibility], unaware: [], replan: true}
