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
