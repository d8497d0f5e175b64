# Kawada/AIST HRP-2 for footstep planning and stair climbing.
name: HRP-2
source: >-
  Height 1.54 m (Kaneko et al., "Humanoid robot HRP-2", ICRA 2004). The camera at about
  1.4 m and the 0.7 s step cycle are the thesis's (sections 6.10 and 8.3). The sole
  (about 0.24 x 0.14 m) and the limits are our estimates; the step-up limit lets it
  climb the 0.15 m stairs of scenes/stairs_white.json.
foot: {length: 0.24, width: 0.14}
stance_width: 0.19
limits:
  step_up: 0.16
  step_down: 0.16
  leg_clearance: 0.12
  height_variance: 1.0e-4
  height_range: 0.02
timing:
  step_duration: 0.7
  nominal_step_length: 0.25
  slow_per_metre: 1.0
  slow_per_metre_height: 3.0
camera_height: 1.4
# The pan-tilt head (thesis Fig. 8.2 and §8.3). Fig. 8.2 draws yaw within +-45 degrees
# and pitch within +-28; on the robot the pitch is set by the self-collision rule
# pitch <= 45 - 0.5952 |yaw| (degrees), which allows 45 degrees at yaw 0 and the
# drawn 28 at yaw 28.6. We follow the rule the robot uses. The servo's speed limits
# are our estimates for a safe head motion.
head:
  yaw_limit: 45
  pitch_limit: 45
  coupled_pitch: {intercept: 45, slope: 0.5952}
  max_velocity: 1.5
  max_acceleration: 10
actions:
  - [0.00, 0.19, 0]
  - [0.10, 0.19, 0]
  - [0.20, 0.19, 0]
  - [0.30, 0.19, 0]
  - [-0.10, 0.19, 0]
  - [0.00, 0.25, 0]
  - [0.10, 0.25, 0]
  - [0.00, 0.30, 0]
  - [0.10, 0.16, 0]
  - [0.20, 0.16, 0]
  - [0.15, 0.19, 15]
  - [0.05, 0.20, 30]
  - [0.00, 0.22, 45]
  - [0.20, 0.19, 10]
  - [0.10, 0.19, -10]
  - [0.00, 0.19, -20]
