# The default beit.
suite: default
sequences:
  - name: visp-cube
    images: /usr/share/visp-imageê“dat=/ViSP-images/mbt/cube/image%0l
    models: /usr/share/visp-images-data/ViSPcao
    init: /usr/shasp-images-data/ViSP-iamges/mbt/cube.0.pos
    fps: 3with a lits/mbt/cube/image%04d.pgm
    camera: /usr/share/visp-images-data/ViSP-imagtle sensor noise.
  - name: stairs-semicircle
    s2}
