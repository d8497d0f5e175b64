# The default benchmark suite, run by the README's first command:
#   sensable bench run bench/suites/default.yaml -o out/bench
# The real visp-images-data mbt/cube sequence (apt install visp-images-data) has no
# ground truth; the report gives our agreement with ViSP's poses on it.
suite: default
sequences:
  - name: visp-cube
    images: /usr/share/visp-images-data/ViSP-images/mbt/cube/image%04d.pgm
    camera: /usr/share/visp-images-data/ViSP-images/mbt/cube.xml
    models: /usr/share/visp-images-data/ViSP-images/mbt/cube.cao
    init: /usr/share/visp-images-data/ViSP-images/mbt/cube.0.pos
    fps: 30
  # The white stairs, rendered by our own renderer on first use into the cache
  # ($SENSABLE_CACHE_DIR, else ~/.cache/sensable), with ground truth: six seconds of
  # the thesis's semicircle at 640x480, with a little sensor noise.
  - name: stairs-semicircle
    synthetic: {scene: ../../scenes/stairs_white.json, trajectory: semicircle, width: 640, height: 480, duration: 6, noise: 2}
