# Harder synthetic sequences at 1024x768, each rendered on first use into the cache:
#   sensable bench run bench/suites/stress.yaml -o out/stress
# Motion blur, a passing occluder, a shaking walking camera and changing exposure, on
# the white and the brick stairs.
suite: stress
sequences:
  - name: blur-semicircle
    synthetic: {scene: ../../scenes/stairs_white.json, trajectory: semicircle, width: 1024, height: 768, duration: 8,
                motion_blur: 0.6, noise: 2}
  - name: occluder-semicircle
    synthetic: {scene: ../../scenes/stairs_white.json, trajectory: semicircle, width: 1024, height: 768, duration: 8,
                occluder: true, noise: 2}
  - name: shake-walking
    synthetic: {scene: ../../scenes/stairs_white.json, trajectory: walking, width: 1024, height: 768, duration: 8, noise: 2}
  - name: lighting-brick
    synthetic: {scene: ../../scenes/stairs_brick.json, trajectory: semicircle, width: 1024, height: 768, duration: 8,
                exposure: 0.4, noise: 3}
