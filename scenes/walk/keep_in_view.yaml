# Thesis §8.4.1: HRP-2 walks to a goal diametrically opposite, behind the white
# stairs, and must keep them in view all the way. The aware plan circles them facing
# them; the unaware one walks past them with the stairs out of view.
name: keep-in-view
robot: hrp2
map: {min: [-3.0, -2.8], max: [4.0, 2.8], resolution: 0.01}
terrain: {scene: ../stairs_white.json, ignore: [floor]}
start: [-2.0, 0.0, 0]
goals: [[3.0, 0.0]]
goal_tolerance: 0.2
duration: 60
planner: {budget: 0.5, first_budget: 0.5, anytime: true, weight: 6, heuristic: dijkstra, torso_guide: {cell: 0.1, headings: 24}}
view: {target: stairs, aware: [visibility], unaware: []}
