# Thesis §8.6: HRP-2 keeps the white stairs in view and unoccluded while it walks past
# them; brick stairs stood on end are in the way of the short route, and hide the
# white stairs from behind them. Both plans keep the target in view (visibility);
# only the aware one knows about occlusion.
name: occlusion
robot: hrp2
map: {min: [-3.2, -1.4], max: [3.2, 3.4], resolution: 0.01}
terrain: {scene: ../occlusion_course.json, ignore: [floor]}
start: [-2.5, -0.2, 0]
goals: [[2.5, -0.2]]
goal_tolerance: 0.2
duration: 90
planner: {budget: 0.5, first_budget: 0.5, anytime: true, weight: 6, heuristic: dijkstra, torso_guide: {cell: 0.1, headings: 24}}
view: {target: stairs, aware: [visibility, occlusion], unaware: [visibility]}
