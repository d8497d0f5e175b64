# Every tracker setting with its default (engine/track/tracker.h). Copy, edit and
# pass with `sensable track --config FILE`; command-line options override the file.
tracker:
  outer_iterations: 2        # fitting rounds per frame (the thesis's "x2")
  max_nodes: 4096
  roi_margin: 6              # pixels beyond the search cutoff around the nodes; -1: whole frame
  gpu_timestamps: false      # per-pass GPU times (the profiler); they slow lavapipe down
  nodes:
    spacing: 10              # pixels between control nodes along an edge
    margin: 2                # pixels kept clear of the image border
    depth_tolerance: 0.01    # relative depth difference that hides a node
    raycast_triangles: 256   # hidden-line test by rays up to this many triangles in all; a depth render above
  search:
    cutoff: 15               # pixels each way along the edge normal
    hypotheses: 4            # k nearest edges per node
    check_direction: false   # count only edges whose gradient is near the normal
    max_angle_deg: 30
    subpixel: true           # refine edges to the gradient-magnitude peak; false: pixel centres
  canny:
    sigma: 1.0
    low: 30
    high: 90
    hysteresis_rounds: 10    # most sweep rounds; they stop when one changes nothing
  irls:
    max_iterations: 10
    tolerance: 0.0001        # pixels of weighted residual RMS change that stop the iteration
    start_from_all_hypotheses: false
  edges:
    crease_angle_deg: 20
    short_edge_sigmas: 2.5
  confidence:
    lost_below: 0.25
    degraded_below: 0.45
  filter:
    enabled: true
    moving_camera: false     # true: a camera moving among static objects (thesis 6.5.4)
    process_noise: 0.01      # sigma_p^2 per second
