# Honda ASIMO (2000 model) for footstep planning.
name: ASIMO
source: >-
  Height 1.20 m (Honda's published specification of the 2000 ASIMO); the step cycle of
  about 0.8 s is the thesis's (section 4.2). The sole, the step limits and the action
  set are our estimates for a robot of that size (Honda publishes none of them); the
  action set follows the shape of Chestnutt et al.'s ASIMO planner: forward, backward,
  side and turning steps from the stance foot.
foot: {length: 0.21, width: 0.12}
stance_width: 0.19
limits:
  step_up: 0.10
  step_down: 0.10
  leg_clearance: 0.08      # flat floor obstacles: markers and low boxes
  height_variance: 1.0e-4  # standard deviation of 1 cm under the sole
  height_range: 0.02       # and its highest and lowest cells within 2 cm
timing:
  step_duration: 0.8
  nominal_step_length: 0.25
  slow_per_metre: 1.0
  slow_per_metre_height: 2.0
camera_height: 1.05
# Left foot relative to the right stance foot: [x forward, y left, yaw degrees].
actions:
  - [0.00, 0.19, 0]
  - [0.10, 0.19, 0]
  - [0.20, 0.19, 0]
  - [0.28, 0.19, 0]
  - [-0.10, 0.19, 0]
  - [0.00, 0.25, 0]
  - [0.10, 0.25, 0]
  - [0.00, 0.30, 0]
  - [0.10, 0.15, 0]
  - [0.20, 0.15, 0]
  - [0.15, 0.19, 15]
  - [0.05, 0.20, 30]
  - [0.00, 0.22, 45]
  - [0.20, 0.19, 10]
  - [0.10, 0.19, -10]
  - [0.00, 0.19, -20]
